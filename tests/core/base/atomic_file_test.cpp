// WriteFileAtomic / ReadFile: a failed write names the path and the reason,
// leaves the old file as it was and no temp file behind; a good one round
// trips, replaces the file and keeps the previous version when asked.
#include "core/base/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/temp_dir.h"

namespace kinevo::core {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test inside the process's scratch folder.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = (kinevo::testing::TestTempDir("kinevo_atomic_file_test") / info->name()).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ::chmod(dir_.c_str(), 0755);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  // Every entry of the folder, sorted.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  std::string Read(const std::string& path) const {
    Expected<std::string> bytes = ReadFile(path);
    EXPECT_TRUE(bytes.ok()) << bytes.message();
    return bytes.ok() ? *bytes : std::string();
  }

  std::string dir_;
  const std::string pid_ = std::to_string(::getpid());
};

TEST_F(AtomicFileTest, RefusesNamesThatAreNoFile) {
  Status s = WriteFileAtomic("", "x", false);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save \"\": not a file name");
  s = WriteFileAtomic(dir_ + "/", "x", false);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save \"" + dir_ + "/\": not a file name");
  s = WriteFileAtomic(dir_, "x", false);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + dir_ + ": it is a directory");
}

TEST_F(AtomicFileTest, MissingFolderNamesThePathAndTheReason) {
  const std::string path = Path("missing/file.json");
  Status s = WriteFileAtomic(path, "x", false);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + path + ": cannot create " + path + ".tmp." + pid_ +
                             ": No such file or directory");
  EXPECT_TRUE(Entries().empty());
}

TEST_F(AtomicFileTest, BlockedTempFileLeavesTheOldFileIntact) {
  // A folder where the temp file must go cannot be removed or opened as a
  // file: the write fails before anything is replaced (and does so for root
  // too, unlike a read-only folder).
  const std::string path = Path("file.json");
  ASSERT_TRUE(WriteFileAtomic(path, "old", false).ok());
  const std::string temp = path + ".tmp." + pid_;
  fs::create_directory(temp);
  Status s = WriteFileAtomic(path, "new", true);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + path + ": cannot create " + temp + ": File exists");
  EXPECT_EQ(Read(path), "old");
  fs::remove(temp);
  EXPECT_EQ(Entries(), std::vector<std::string>{"file.json"});
}

TEST_F(AtomicFileTest, FailedBackupLeavesTheOldFileIntactAndNoTempFile) {
  const std::string path = Path("file.json");
  ASSERT_TRUE(WriteFileAtomic(path, "old", false).ok());
  fs::create_directory(BackupPathFor(path));  // the backup cannot replace a folder
  Status s = WriteFileAtomic(path, "new", true);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + path + ": cannot keep the previous version as " + path +
                             ".bak: Is a directory");
  EXPECT_EQ(Read(path), "old");
  EXPECT_EQ(Entries(), (std::vector<std::string>{"file.json", "file.json.bak"}));
}

TEST_F(AtomicFileTest, ReadFileNamesThePathAndRefusesOversizedFiles) {
  const std::string missing = Path("missing.json");
  Expected<std::string> r = ReadFile(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "cannot open " + missing + ": No such file or directory");
  r = ReadFile(dir_);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "cannot read " + dir_ + ": it is a directory");
  const std::string path = Path("ten.txt");
  ASSERT_TRUE(WriteFileAtomic(path, "0123456789", false).ok());
  r = ReadFile(path, 9);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "cannot read " + path + ": the file is 10 bytes, over the limit of 9 bytes");
  r = ReadFile(path, 10);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(*r, "0123456789");
}

TEST_F(AtomicFileTest, RoundTripsEveryByteAndLeavesNoTempFile) {
  std::string bytes;
  for (int i = 0; i < 3 * 65536 + 17; ++i) bytes += static_cast<char>(i * 31 % 256);
  const std::string path = Path("data.bin");
  ASSERT_TRUE(WriteFileAtomic(path, bytes, false).ok());
  EXPECT_EQ(Read(path), bytes);
  ASSERT_TRUE(WriteFileAtomic(path, "", false).ok());
  EXPECT_EQ(Read(path), "");
  EXPECT_EQ(Entries(), std::vector<std::string>{"data.bin"});
}

TEST_F(AtomicFileTest, KeepsThePreviousVersionOnlyWhenAsked) {
  const std::string path = Path("file.json");
  ASSERT_TRUE(WriteFileAtomic(path, "one", true).ok());
  EXPECT_FALSE(fs::exists(BackupPathFor(path)));  // nothing to keep yet
  ASSERT_TRUE(WriteFileAtomic(path, "two", true).ok());
  EXPECT_EQ(Read(BackupPathFor(path)), "one");
  ASSERT_TRUE(WriteFileAtomic(path, "three", false).ok());
  EXPECT_EQ(Read(path), "three");
  EXPECT_EQ(Read(BackupPathFor(path)), "one");  // left alone
  EXPECT_EQ(BackupPathFor(path), path + ".bak");
  EXPECT_EQ(Entries(), (std::vector<std::string>{"file.json", "file.json.bak"}));
}

TEST_F(AtomicFileTest, ReplacedFileKeepsItsPermissions) {
  const std::string path = Path("file.json");
  ASSERT_TRUE(WriteFileAtomic(path, "one", false).ok());
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  ASSERT_TRUE(WriteFileAtomic(path, "two", true).ok());
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

}  // namespace
}  // namespace kinevo::core
