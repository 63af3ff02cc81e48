#pragma once
// The state type of a scene. The library now names it system::State<SceneT> (sized by the
// scene); tests written before the redesign name it through this alias.
#include "flexcond/system/state.hpp"

namespace flexcond::test {

template <class SceneT>
using StateOf = system::State<SceneT>;

}  // namespace flexcond::test
