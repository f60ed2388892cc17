#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "arcik/errors.hpp"
#include "arcik/io/atomic_file.hpp"

using namespace arcik;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(ARCIK_BINARY_DIR) / "test_output" / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int entries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("writeFileAtomically creates parents, writes, replaces and leaves no temporary", "[io]") {
  const fs::path dir = freshDir("atomic");
  const fs::path file = dir / "a" / "b" / "out.csv";
  writeFileAtomically(file.string(), "first\n");
  CHECK(slurp(file) == "first\n");
  const std::string big(1 << 20, 'x');  // larger than one write() may take
  writeFileAtomically(file.string(), big);
  CHECK(slurp(file) == big);
  writeFileAtomically(file.string(), "");
  CHECK(fs::file_size(file) == 0);
  CHECK(entries(file.parent_path()) == 1);  // only out.csv: the temporaries were renamed away
  fs::remove_all(dir);
}

TEST_CASE("writeFileAtomically reports the path and the reason on failure", "[io]") {
  const fs::path dir = freshDir("atomic_fail");
  fs::create_directories(dir);
  const fs::path blocker = dir / "plain_file";
  writeFileAtomically(blocker.string(), "not a directory");
  // A regular file where a directory is needed: ENOTDIR / EEXIST from create_directories.
  const std::string bad = (blocker / "sub" / "out.txt").string();
  try {
    writeFileAtomically(bad, "x");
    FAIL("no throw");
  } catch (const Error& e) {
    const std::string msg = e.what();
    CHECK(msg.find(bad) != std::string::npos);
    CHECK(msg.find("cannot") == 0);
  }
  // A directory where the file should go: the rename fails and the temporary is removed.
  const fs::path as_dir = dir / "is_a_dir";
  fs::create_directories(as_dir / "child");
  CHECK_THROWS_AS(writeFileAtomically(as_dir.string(), "x"), Error);
  CHECK(entries(dir) == 2);  // plain_file and is_a_dir, no leftover temporary
  CHECK_THROWS_AS(writeFileAtomically("", "x"), Error);
  fs::remove_all(dir);
}

TEST_CASE("AtomicFileWriter streams chunks, publishes on commit and abandons otherwise", "[io]") {
  const fs::path dir = freshDir("atomic_stream");
  const fs::path file = dir / "stream.json";
  writeFileAtomically(file.string(), "old\n");
  {
    AtomicFileWriter w(file.string());
    std::string expected;
    for (int i = 0; i < 5000; ++i) {  // many small chunks and one larger than the buffer
      const std::string chunk = "record " + std::to_string(i) + "\n";
      w.append(chunk);
      expected += chunk;
    }
    const std::string big(200000, 'y');
    w.append(big);
    expected += big;
    CHECK(slurp(file) == "old\n");  // nothing visible before commit
    CHECK(fs::exists(w.temporaryPath()));
    CHECK(w.bytesWritten() == expected.size());
    w.commit();
    CHECK(slurp(file) == expected);
    CHECK_THROWS_AS(w.append("late"), Error);
  }
  std::string tmp;
  {
    AtomicFileWriter w(file.string());
    w.append("never published");
    tmp = w.temporaryPath();
    CHECK(fs::exists(tmp));
  }  // destroyed uncommitted: the temporary goes, the file stays
  CHECK_FALSE(fs::exists(tmp));
  CHECK(slurp(file).rfind("record 0\n", 0) == 0);
  CHECK(entries(dir) == 1);
  fs::remove_all(dir);
}

TEST_CASE("writers refuse to replace what is not a regular file", "[io]") {
  const fs::path dir = freshDir("atomic_special");
  fs::create_directories(dir);
  CHECK_THROWS_AS(writeFileAtomically("/dev/null", "x"), OutputPathError);
  const fs::path target = dir / "target.txt";
  writeFileAtomically(target.string(), "keep");
  fs::create_symlink("target.txt", dir / "link.txt");
  CHECK_THROWS_AS(writeFileAtomically((dir / "link.txt").string(), "x"), OutputPathError);
  CHECK(fs::is_symlink(dir / "link.txt"));
  CHECK(slurp(target) == "keep");
  CHECK(entries(dir) == 2);
  fs::remove_all(dir);
}

TEST_CASE("checkOutputs refuses devices, links, inputs, duplicates and unwritable places", "[io]") {
  const fs::path dir = freshDir("check_outputs");
  fs::create_directories(dir / "sub");
  const std::string scene = (dir / "scene.yaml").string();
  writeFileAtomically(scene, "robot: {}\n");
  fs::create_hard_link(scene, dir / "hard.yaml");
  fs::create_symlink("scene.yaml", dir / "soft.yaml");
  writeFileAtomically((dir / "file").string(), "");
  auto refused = [&](const std::vector<OutputSpec>& outs, const std::string& reason) {
    try {
      checkOutputs(outs, {scene});
      FAIL("accepted: " << outs.back().path);
    } catch (const OutputPathError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(reason) != std::string::npos);
      CHECK(std::string(e.what()).find(outs.back().label) == 0);
    }
  };
  const std::string d = dir.string();
  refused({{"/dev/null", "--out"}}, "a device");
  refused({{d + "/soft.yaml", "--out"}}, "symbolic link");
  refused({{scene, "--out"}}, "is the input file");
  refused({{d + "/hard.yaml", "--out"}}, "is the input file");                 // same inode
  refused({{d + "/./sub/../scene.yaml", "--out"}}, "is the input file");      // another spelling
  refused({{d + "/nosuch/../scene.yaml", "--out"}}, "is the input file");     // through a missing dir
  refused({{d + "/r.json", "--out"}, {d + "/sub/../r.json", "--figure"}}, "is the same file as --out");
  refused({{d + "/sub", "--out"}}, "is a directory");
  refused({{d + "/sub/", "--out"}}, "names a directory");
  refused({{d + "/file/x.json", "--out"}}, "is not a directory");
  refused({{"/proc/arcik_x.json", "--out"}}, "cannot write in the directory");
  refused({{"", "--json"}}, "empty");
  if (::geteuid() != 0) {
    fs::create_directories(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    refused({{d + "/ro/x.json", "--out"}}, "cannot write in the directory");
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
  // Valid: new files (also under directories still to be made) and a regular file to replace.
  CHECK_NOTHROW(checkOutputs({{d + "/r.json", "--out"}, {d + "/new/deeper/r.png", "--figure"}, {d + "/file", "--json"}},
                             {scene}));
  CHECK_FALSE(fs::exists(dir / "new"));  // nothing created
  fs::remove_all(dir);
}

TEST_CASE("removeStaleTemporaries removes only dead processes' temporaries of that output", "[io]") {
  const fs::path dir = freshDir("stale");
  fs::create_directories(dir);
  const std::string out = (dir / "r.json").string();
  // A temporary name of ours, from this process (alive): kept.
  const std::string alive = temporaryPathFor(out);
  writeFileAtomically(alive, "x");
  const std::string base = fs::path(alive).filename().string();  // .r.json.tmp.<pid>@<host>.<...>
  const std::string after_pid = base.substr(base.find('@'));
  // pid 2^22 + 1 is above Linux's pid_max limit (2^22): never alive.
  const std::string dead = (dir / (".r.json.tmp.4194305" + after_pid)).string();
  const std::string dead_old = (dir / ".r.json.tmp.4194305.1f.2e.0").string();
  const std::string dead_png = (dir / (".r.json.tmp.4194305" + after_pid + ".png")).string();
  const std::string other_host = (dir / ".r.json.tmp.4194305@elsewhere.1f.2e.0").string();
  const std::string other_file = (dir / (".q.json.tmp.4194305" + after_pid)).string();
  const std::string not_ours = (dir / ".r.json.tmp.whatever").string();
  for (const auto& p : {dead, dead_old, dead_png, other_host, other_file, not_ours}) writeFileAtomically(p, "x");
  CHECK(removeStaleTemporaries(out) == 3);
  CHECK_FALSE(fs::exists(dead));
  CHECK_FALSE(fs::exists(dead_old));
  CHECK_FALSE(fs::exists(dead_png));
  for (const auto& p : {alive, other_host, other_file, not_ours}) CHECK(fs::exists(p));
  // The writers clean up beside their destination, too.
  writeFileAtomically(dead, "x");
  writeFileAtomically(out, "{}");
  CHECK_FALSE(fs::exists(dead));
  CHECK(removeStaleTemporaries((dir / "missing_dir" / "x").string()) == 0);
  fs::remove_all(dir);
}
