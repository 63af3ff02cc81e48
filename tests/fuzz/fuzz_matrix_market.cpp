// libFuzzer target: the Matrix Market reader (import/matrix_market.hpp). Input: the stiffness and
// mass matrices, the node table and the DOF map, separated by lines "=====".
#include "flexcond/import/matrix_market.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flexcond;
  const std::vector<std::string_view> p = fuzz::split_parts(data, size, 4);
  import::MatrixMarketFiles files;
  files.stiffness = fuzz::write_file("K.mtx", p[0]);
  files.mass = fuzz::write_file("M.mtx", p[1]);
  files.nodes = fuzz::write_file("nodes.txt", p[2]);
  files.dof_map = fuzz::write_file("dofs.txt", p[3]);
  files.node_sets["ROOT"] = {1};
  fuzz::expect_named_errors([&] { (void)import::read_matrix_market(files); });
  return 0;
}
