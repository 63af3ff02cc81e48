#pragma once
// Names of the reduction methods (a light header, usable where no reduction code is compiled).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif

namespace flexcond::reduction {

enum class Method { normal_modes, craig_bampton, enhanced_craig_bampton };

inline const char* to_string(Method m) {
  switch (m) {
    case Method::normal_modes: return "normal";
    case Method::craig_bampton: return "CB";
    case Method::enhanced_craig_bampton: return "ECB";
  }
  return "?";
}

}  // namespace flexcond::reduction
