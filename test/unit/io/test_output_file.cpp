// Outputs appear under their name only when complete (docs/reliability.md): a partial
// file never has the real name, and a failed write names the file and the reason.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "sea_target_geolocation/io/output_file.h"

namespace sea_target_geolocation {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("seageo_output_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

TEST(OutputFile, AppearsOnlyWhenCommitted) {
  const fs::path dir = scratch();
  const std::string path = (dir / "results.csv").string();
  {
    OutputFile file(path);
    file.write("stamp,frame\n");
    file.stream() << "1,2\n";
    EXPECT_FALSE(fs::exists(path));
    ASSERT_EQ(names(dir).size(), 1u);
    EXPECT_EQ(names(dir)[0], ".results.csv.partial-" + std::to_string(::getpid()));  // hidden, names its run
    file.commit();
  }
  std::ifstream in(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "stamp,frame\n1,2\n");
  {
    OutputFile again(path);  // a second run that fails: the first run's file stays
    again.write("half a");
  }
  std::ifstream kept(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "stamp,frame\n1,2\n");
  EXPECT_EQ(names(dir).size(), 1u);
  fs::remove_all(dir);
}

TEST(OutputFile, AFailedWriteNamesTheFileAndTheReason) {
  const fs::path dir = scratch();
  const std::string path = (dir / "big.csv").string();
  // A file-size limit fails writes as a full disk does (EFBIG instead of ENOSPC).
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  const auto previous = ::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    OutputFile file(path);
    const std::string row(1000, 'x');
    for (int i = 0; i < 200; ++i) file.write(row);
    file.commit();
  } catch (const OutputError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, previous);
  EXPECT_EQ(message, path + ": write failed: File too large");
  EXPECT_TRUE(names(dir).empty());  // neither the file nor its partial
  EXPECT_THROW(OutputFile((dir / "no" / "such" / "dir.csv").string()), OutputError);
  fs::remove_all(dir);
}

TEST(OutputFile, PartialsOfRunsThatDiedAreRemoved) {
  const fs::path dir = scratch();
  std::ofstream(dir / ".results.csv.partial-999999999") << "x";  // no such process
  const std::string mine = ".report.md.partial-" + std::to_string(::getpid());
  std::ofstream(dir / mine) << "y";
  std::ofstream(dir / "notes.partial-1") << "z";  // not ours: not hidden
  EXPECT_EQ(removeAbandonedPartials(dir.string()), 1u);
  EXPECT_TRUE(fs::exists(dir / mine));
  EXPECT_TRUE(fs::exists(dir / "notes.partial-1"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sea_target_geolocation
