#pragma once
// Names of the reduction methods (a light header, usable where no reduction code is compiled).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif

namespace flexcond::reduction {

enum class Method { normal_modes, craig_bampton, enhanced_craig_bampton };

/// Eigen-solver of the interior modes: dense for small blocks, Spectra shift-invert Lanczos for
/// large ones (automatic: dense up to 1200 DOFs or when a third of the block is asked for).
enum class EigenSolver { automatic, dense, sparse };

inline const char* to_string(Method m) {
  switch (m) {
    case Method::normal_modes: return "normal";
    case Method::craig_bampton: return "CB";
    case Method::enhanced_craig_bampton: return "ECB";
  }
  return "?";
}

}  // namespace flexcond::reduction
