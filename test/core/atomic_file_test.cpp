// Tests of AtomicFile: commit replaces the target, failures leave the old file and no debris.
#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "../io/test_dir.h"
#include "core/error.h"

namespace radmesh {
namespace {

using test::readFile;
using test::ScratchDirectory;

TEST(AtomicFile, CommitCreatesTheTargetAndNoTemporaryRemains) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out.txt";
  {
    AtomicFile file(target);
    file.stream() << "hello";
    // Before commit the content is elsewhere: the target does not exist yet.
    EXPECT_FALSE(std::filesystem::exists(target));
    file.commit();
  }
  EXPECT_EQ(readFile(target), "hello");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, CommitReplacesExistingContent) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out.txt";
  std::ofstream(target) << "old content that is longer";
  {
    AtomicFile file(target);
    file.stream() << "new";
    file.commit();
  }
  EXPECT_EQ(readFile(target), "new");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, TemporaryIsHiddenBesideTheTarget) {
  ScratchDirectory dir;
  const auto target = dir.path() / "mesh.ply";
  AtomicFile file(target);
  file.stream() << "x";
  file.stream().flush();
  const auto entries = dir.entries();
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].rfind(".mesh.ply.tmp-", 0), 0u) << entries[0];
}

TEST(AtomicFile, ExceptionMidWriteKeepsOldContentAndLeavesNoTemporary) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out.txt";
  std::ofstream(target) << "old";
  EXPECT_THROW(
      {
        AtomicFile file(target);
        file.stream() << "half of the new cont";
        file.stream().flush();  // make sure the temporary really holds data on disk
        throw std::runtime_error("simulated failure while writing");
      },
      std::runtime_error);
  EXPECT_EQ(readFile(target), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, TwoWritersToOneTargetUseDistinctTemporaries) {
  ScratchDirectory dir;
  const auto target = dir.path() / "out.txt";
  AtomicFile first(target);
  AtomicFile second(target);
  first.stream() << "first";
  second.stream() << "second";
  first.stream().flush();
  second.stream().flush();
  EXPECT_EQ(dir.entries().size(), 2u);
  first.commit();
  second.commit();  // last commit wins, and neither corrupted the other
  EXPECT_EQ(readFile(target), "second");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, MissingDirectoryFailsClearlyAndCreatesNothing) {
  ScratchDirectory dir;
  const auto target = dir.path() / "no-such-dir" / "out.ply";
  try {
    AtomicFile file(target);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(target.string()), std::string::npos) << message;
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "no-such-dir"));
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, TargetThatIsADirectoryIsRejected) {
  ScratchDirectory dir;
  std::filesystem::create_directory(dir.path() / "taken");
  EXPECT_THROW(AtomicFile(dir.path() / "taken"), InputError);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken"});
}

TEST(AtomicFile, FailedRenameThrowsNamingTheTargetAndCleansUp) {
  // A directory created AFTER the AtomicFile opened makes the final rename fail (a file cannot
  // replace a non-empty directory), exercising commit()'s error path.
  ScratchDirectory dir;
  const auto target = dir.path() / "late";
  AtomicFile file(target);
  file.stream() << "data";
  std::filesystem::create_directories(target / "child");
  try {
    file.commit();
    FAIL() << "expected commit to fail";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(target.string()), std::string::npos) << message;
    EXPECT_NE(message.find("cannot move"), std::string::npos) << message;
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"late"});
  EXPECT_TRUE(std::filesystem::is_directory(target / "child"));
}

TEST(AtomicFile, WriteErrorIsReportedAtCommit) {
  // A real ENOSPC needs a full file system we cannot create here, so set the state a failed
  // write leaves behind (badbit): commit must refuse to publish, keeping the old target.
  ScratchDirectory dir;
  const auto target = dir.path() / "out.txt";
  std::ofstream(target) << "old";
  AtomicFile file(target);
  file.stream() << "partial";
  file.stream().setstate(std::ios::badbit);
  EXPECT_THROW(file.commit(), std::runtime_error);
  EXPECT_EQ(readFile(target), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

}  // namespace
}  // namespace radmesh
