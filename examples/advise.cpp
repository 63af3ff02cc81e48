// The mode/step advisor as a command: the cheapest configuration of the measured study whose
// error on the named output is within the budget, with its predicted error and cost.
//
//   advise --budget 1e-3 [--output tip|frequency|energy] [--scene single|ten_link] [--study FILE]
//
// FILE defaults to results/accuracy_vs_time.csv (scripts/bench.sh) when it exists, else to the
// copy of the last measured study in docs/data/. The study's reference, horizon and error
// measures are in docs/results.md.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "flexcond/study/advisor.hpp"

using namespace flexcond::study;

int main(int argc, char** argv) {
  double budget = -1.0;
  Output output = Output::tip_position;
  std::string scene = "single", study;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--budget") budget = std::atof(v.c_str());
    else if (k == "--scene") scene = v;
    else if (k == "--study") study = v;
    else if (k == "--output" && v == "tip") output = Output::tip_position;
    else if (k == "--output" && v == "frequency") output = Output::frequency;
    else if (k == "--output" && v == "energy") output = Output::energy;
    else {
      std::fprintf(stderr, "advise: unknown option %s %s\n", k.c_str(), v.c_str());
      return 2;
    }
  }
  if (!(budget > 0.0)) {
    std::fprintf(stderr, "usage: advise --budget B [--output tip|frequency|energy] [--scene single|ten_link] [--study FILE]\n");
    return 2;
  }
  if (study.empty())
    study = std::filesystem::exists("results/accuracy_vs_time.csv") ? "results/accuracy_vs_time.csv"
                                                                    : FLEXCOND_SOURCE_DIR "/docs/data/accuracy_vs_time.csv";
  try {
    const std::vector<StudyPoint> pts = read_study_file(study);
    const std::optional<StudyPoint> p = advise(pts, scene, output, budget);
    if (!p) {
      std::printf("no configuration of %s (%s pendulum) meets a %s error of %g\n", study.c_str(), scene.c_str(),
                  to_string(output), budget);
      return 1;
    }
    const char* unit = output == Output::tip_position ? " m" : "";
    std::printf("%s pendulum, %s error <= %g%s: %s, %d modes, %s, %s %g\n", scene.c_str(), to_string(output), budget,
                unit, flexcond::reduction::to_string(p->method), p->modes, to_string(p->integrator),
                p->integrator == Integrator::dopri5 ? "rtol" : "step", p->step);
    std::printf("  predicted: %s error %.3g%s (tip %.3g m, frequency %.3g, energy %.3g), %.4g s per simulated s\n",
                to_string(output), p->error(output), unit, p->tip_error, p->frequency_error, p->energy_error, p->cost);
    std::printf("  from %s\n", study.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "advise: %s\n", e.what());
    return 2;
  }
  return 0;
}
