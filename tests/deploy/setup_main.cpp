// Set-up and run: the same link reduced in process.
#include <cstdio>

#include "flexcond/scenes/link_spec.hpp"
#include "scene.hpp"

int main() {
  flexcond::scenes::LinkSpec spec;
  spec.length = 0.8;
  spec.elements = 10;
  return run_deploy("setup", flexcond::scenes::make_link<4>(spec));
}
