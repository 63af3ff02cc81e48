// Run-time only, with the examples' default link from the installed flexcond::default_links.
#include "flexcond/scenes/default_link.hpp"
#include "scene.hpp"

int main() { return run_deploy("default", flexcond::scenes::default_link<4>(), 1.0); }
