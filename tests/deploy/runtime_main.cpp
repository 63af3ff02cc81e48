// Run-time only: the body comes from the header flexcond-reduce wrote at build time.
#include <cstdio>

#include "deploy_link.hpp"
#include "scene.hpp"

int main() { return run_deploy("runtime", flexcond_bodies::deploy_link(), 0.8); }
