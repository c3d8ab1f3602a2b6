// The program's allocator policy (rerun_with_huge_page_allocator, sqe/cli.h): `sqe` runs itself again
// with glibc's malloc on transparent huge pages, says so under --verbose, leaves a user's own
// GLIBC_TUNABLES alone, and writes the same bytes either way. And the process's OpenMP entry.
#include <fstream>

#include "sqe/io/mesh_io.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

const char* const kPolicyNote = "allocator: malloc on transparent huge pages, freed memory kept";

/// `sqe deform` of a 60 x 30 grid at beta 0.4 on 2 threads with `environment` before the
/// program; returns the run and the output mesh's bytes.
std::pair<CliRun, std::string> deform_grid(const std::string& environment, const std::string& name) {
  const std::string mesh = test::temp_path("allocator_grid.obj");
  const std::string handles = test::temp_path("allocator_handles.txt");
  write_obj(mesh, planar_grid(60, 30, 2.0, 1.0));
  std::ofstream(handles) << "0 0 0\n60 2 0.5\n1890 0 1.2\n";
  const std::string out = test::temp_path(name + ".obj");
  std::remove(out.c_str());
  const CliRun run = run_shell(environment + " " SQE_CLI_PATH " deform " + mesh + " --handles " + handles +
                               " --energy arap --iterations 5 --beta 0.4 --threads 2 --verbose --out " + out);
  return {run, read_text(out)};
}

TEST(CliAllocator, RunsOnHugePagesAndWritesTheSameBytesAsGlibcsDefaults) {
  const auto [policy, policy_bytes] = deform_grid("env -u GLIBC_TUNABLES -u SQE_ALLOCATOR", "allocator_policy");
  ASSERT_EQ(policy.exit_code, 0) << policy.output;
  const auto [plain, plain_bytes] = deform_grid("env -u GLIBC_TUNABLES SQE_ALLOCATOR=default", "allocator_default");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_FALSE(policy_bytes.empty());
  EXPECT_EQ(policy_bytes, plain_bytes) << "the allocator changed the result";
  if (policy.output.find("allocator: the sanitizer's") != std::string::npos)
    GTEST_SKIP() << "a sanitizer build keeps the sanitizer's allocator";
  EXPECT_NE(plain.output.find("allocator: glibc's defaults (SQE_ALLOCATOR=default)"), std::string::npos) << plain.output;
  EXPECT_NE(policy.output.find(kPolicyNote), std::string::npos) << policy.output;
  EXPECT_NE(policy.output.find("glibc.malloc.hugetlb=1"), std::string::npos) << policy.output;
}

TEST(CliAllocator, AUsersOwnHugePageTunableIsLeftAsItIs) {
  const auto [run, bytes] = deform_grid("env -u SQE_ALLOCATOR GLIBC_TUNABLES=glibc.malloc.hugetlb=0", "allocator_user");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(bytes.empty());
  EXPECT_EQ(run.output.find(kPolicyNote), std::string::npos) << run.output;
  if (run.output.find("allocator: the sanitizer's") == std::string::npos) {
    EXPECT_NE(run.output.find("allocator: glibc's, as GLIBC_TUNABLES=glibc.malloc.hugetlb=0 sets it"), std::string::npos)
        << run.output;
  }
}

TEST(CliAllocator, RunsAgainAtMostOnce) {
  // SQE_ALLOCATOR is what the first run leaves for the second: with it set and no tunables (a
  // loader that dropped them), the program runs as it is rather than once more.
  const auto [run, bytes] = deform_grid("env -u GLIBC_TUNABLES SQE_ALLOCATOR=huge-pages", "allocator_once");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(bytes.empty());
  EXPECT_EQ(run.output.find(kPolicyNote), std::string::npos) << run.output;
  if (run.output.find("allocator: the sanitizer's") == std::string::npos) {
    EXPECT_NE(run.output.find("allocator: glibc's defaults (SQE_ALLOCATOR=huge-pages and GLIBC_TUNABLES without"),
              std::string::npos)
        << run.output;
  }
}

TEST(CliAllocator, TheUsersOwnMallocTunablesWinOverThePolicys) {
  const auto [run, bytes] =
      deform_grid("env -u SQE_ALLOCATOR GLIBC_TUNABLES=glibc.malloc.top_pad=4096", "allocator_user_pad");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(bytes.empty());
  if (run.output.find("allocator: the sanitizer's") != std::string::npos) GTEST_SKIP() << "a sanitizer build";
  // glibc applies the entries in order: the user's, after the policy's, decides.
  EXPECT_NE(run.output.find("glibc.malloc.top_pad=67108864:glibc.malloc.top_pad=4096"), std::string::npos) << run.output;
}

/// The end of a long LD_DEBUG record, for a failure message.
std::string last_lines(const std::string& output) { return output.substr(output.size() > 4000 ? output.size() - 4000 : 0); }

/// The last LD_DEBUG=bindings line in `output` that binds libcholmod's `symbol` ("binding file
/// .../libcholmod.so.3 [0] to LIBRARY [0]: normal symbol"), up to the symbol; empty if none.
std::string cholmods_binding_of(const std::string& output, const std::string& symbol) {
  const std::string quoted = "`" + symbol + "'";
  std::string binding;
  for (size_t at = output.find(quoted); at != std::string::npos; at = output.find(quoted, at + 1)) {
    const size_t start = output.rfind('\n', at) + 1;
    const std::string line = output.substr(start, at - start);
    if (line.find("libcholmod") != std::string::npos) binding = line;
  }
  return binding;
}

#ifdef SQE_TESTS_CHOLMOD_OPENMP
// In the program too, CHOLMOD's OpenMP regions enter through sqe's GOMP_parallel
// (backends/src/openmp_inline_regions.cpp), not libgomp's: the dynamic loader's record of the
// binding (LD_DEBUG=bindings) for an LSCM run, whose factorisation opens them.
TEST(CliProcess, CholmodsOpenMpRegionsEnterThroughSqe) {
  const std::string mesh = test::temp_path("openmp_disk.obj"), out = test::temp_path("openmp_uv.obj");
  write_obj(mesh, planar_grid(20, 20, 1.0, 1.0));
  const CliRun run = run_shell("LD_DEBUG=bindings " SQE_CLI_PATH " parametrize " + mesh + " --method lscm --solver cholmod --out " + out);
  ASSERT_EQ(run.exit_code, 0) << last_lines(run.output);
  const std::string cholmods_binding = cholmods_binding_of(run.output, "GOMP_parallel");
  ASSERT_FALSE(cholmods_binding.empty()) << "no binding of CHOLMOD's GOMP_parallel recorded";
  const size_t to = cholmods_binding.find(" to ");
  ASSERT_NE(to, std::string::npos) << cholmods_binding;
  EXPECT_NE(cholmods_binding.find("libsqe_backends", to), std::string::npos) << cholmods_binding;
}
#endif

// CHOLMOD's BLAS calls go to the system's libblas.so.3 (whichever the alternatives choose), not
// to a BLAS that sqe's own libraries recorded (ATLAS's libf77blas, which Ceres's CMake package
// names): the loader's bindings with every symbol bound at load (LD_BIND_NOW).
TEST(CliProcess, CholmodsBlasIsTheSystemsLibblas) {
  const CliRun run = run_shell("LD_BIND_NOW=1 LD_DEBUG=bindings " SQE_CLI_PATH " --version");
  ASSERT_EQ(run.exit_code, 0) << last_lines(run.output);
  const std::string binding = cholmods_binding_of(run.output, "dgemm_");
  if (binding.empty()) GTEST_SKIP() << "no binding of CHOLMOD's dgemm_ recorded (a build without CHOLMOD?)";
  const size_t to = binding.find(" to ");
  ASSERT_NE(to, std::string::npos) << binding;
  EXPECT_TRUE(binding.find("libblas.so.3", to) != std::string::npos || binding.find("openblas", to) != std::string::npos)
      << binding;
  EXPECT_EQ(binding.find("f77blas", to), std::string::npos) << binding;
}

}  // namespace
}  // namespace sqe
