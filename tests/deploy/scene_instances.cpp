// The consumer's one file that compiles the scene's integrators.
#include "scene.hpp"

FLEXCOND_INSTANTIATE_INTEGRATORS(DeployScene)
