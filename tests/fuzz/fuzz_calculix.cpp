// libFuzzer target: the CalculiX reader (import/calculix.hpp) on a deck and its matrix run's
// files. Input: job.inp, job.dof, job.sti and job.mas, separated by lines "=====".
#include "flexcond/import/calculix.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flexcond;
  const std::vector<std::string_view> p = fuzz::split_parts(data, size, 4);
  fuzz::write_file("job.inp", p[0]);
  fuzz::write_file("job.dof", p[1]);
  fuzz::write_file("job.sti", p[2]);
  fuzz::write_file("job.mas", p[3]);
  fuzz::expect_named_errors([&] { (void)import::read_calculix(fuzz::scratch_dir() + "/job"); });
  return 0;
}
