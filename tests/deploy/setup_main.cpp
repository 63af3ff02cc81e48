// Set-up and run: the same links reduced in process (the consumer's link, then the default link).
#include <cstdio>

#include "flexcond/scenes/link_spec.hpp"
#include "scene.hpp"

int main(int argc, char** argv) {
  if (argc > 1) return run_deploy("setup", flexcond::scenes::make_link<4>({}), 1.0);  // the default link
  flexcond::scenes::LinkSpec spec;
  spec.length = 0.8;
  spec.elements = 10;
  return run_deploy("setup", flexcond::scenes::make_link<4>(spec), 0.8);
}
