#pragma once
// A body of a scene that refers to a model held once for several bodies: the links of a chain of
// identical links. Each body keeps its own state and workspace (system::SceneData); only the
// immutable model is shared, so a scene of N such links holds one copy of the invariants instead
// of N (12 kB at 8 modes, 0.3 MB at 64): memory an embedded target does not have, and cache the
// step does not walk through (measured: 2-4 % off the real-time step at 10 links, 7-8 % at 200,
// docs/performance.md). A scene's bodies are FlexibleBodyModel values, SharedModel handles, or both;
// the run-time wing reads either through body::model_of.
#include <concepts>
#include <memory>
#include <utility>

#include "flexcond/body/flexible_body_model.hpp"
#include "flexcond/core/setup_error.hpp"

namespace flexcond::body {

template <int NM, class S = double>
class SharedModel {
 public:
  using Model = FlexibleBodyModel<NM, S>;
  using Scalar = S;
  static constexpr int nm = NM;
  static constexpr int nq = Model::nq;
  static constexpr int nv = Model::nv;

  /// Shares a model the caller already holds in a shared_ptr (set-up code; null is an error).
  explicit SharedModel(std::shared_ptr<const Model> model) : model_(std::move(model)) {
    if (!model_) setup_error("flexcond: SharedModel needs a model (null pointer)");
  }
  /// Refers to a model the caller keeps alive, unchanged, for as long as the scene (a static or
  /// global model, e.g. `static const auto link = flexcond_bodies::arm_link();` from a generated body
  /// header): nothing is allocated or owned. A temporary is refused at compile time.
  static SharedModel referring_to(const Model& model) noexcept {
    return SharedModel(std::shared_ptr<const Model>(std::shared_ptr<const Model>{}, &model), Unchecked{});
  }
  static SharedModel referring_to(const Model&&) = delete;

  const Model& model() const noexcept { return *model_; }
  int num_nodes() const noexcept { return model_->num_nodes(); }
  /// How many handles share the model (0 for referring_to): set-up diagnostics and tests.
  long use_count() const noexcept { return model_.use_count(); }

 private:
  struct Unchecked {};
  SharedModel(std::shared_ptr<const Model> model, Unchecked) noexcept : model_(std::move(model)) {}
  std::shared_ptr<const Model> model_;
};

/// One copy of `model` on the heap, for the bodies that share it (set-up code). Scenes copied from
/// one another share it too: the model must not change while a scene uses it.
template <int NM, class S>
SharedModel<NM, S> share(const FlexibleBodyModel<NM, S>& model) {
  return SharedModel<NM, S>(std::make_shared<const FlexibleBodyModel<NM, S>>(model));
}

/// The model a body of a scene stands for: the body itself, or the model it shares.
template <int NM, class S>
const FlexibleBodyModel<NM, S>& model_of(const FlexibleBodyModel<NM, S>& body) noexcept {
  return body;
}
template <int NM, class S>
const FlexibleBodyModel<NM, S>& model_of(const SharedModel<NM, S>& body) noexcept {
  return body.model();
}

/// What a scene takes as a body: a model, or a handle to one (model_of reads either), with the
/// mode count and scalar the scene's sizes are computed from.
template <class B>
concept SceneBody = requires(const B& b) {
  typename B::Scalar;
  { B::nm } -> std::convertible_to<int>;
  { b.num_nodes() } -> std::convertible_to<int>;
  { model_of(b) } -> std::same_as<const FlexibleBodyModel<B::nm, typename B::Scalar>&>;
};

}  // namespace flexcond::body
