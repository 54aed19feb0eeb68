// Output folders: replaced only when they are cmgatlas's own, their temporaries unique and cleaned up only when they
// carry the marker of a run that is gone.

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <doctest/doctest.h>

#include "atlas/runner/output_folder.h"
#include "errors/input_error.h"
#include "test_support.h"

namespace fs = std::filesystem;
using cmgatlas::InputError;
using namespace cmgatlas::atlas;

namespace {

fs::path fresh(const std::string& name) { return cmgatlas::test::fresh_dir("output_folder_unit/" + name); }

void write(const fs::path& p, const std::string& text) { cmgatlas::test::write_file(p.string(), text); }

// Writes `name` into a new output folder of `kind` at `out` and puts it in place.
void write_output(const fs::path& out, const std::string& kind, const std::string& name) {
  OutputFolder f(out, kind);
  write(f.dir() / name, "new");
  f.commit();
}

}  // namespace

TEST_CASE("A folder of the user's is refused before anything is written, and its files stay") {
  const fs::path p = fresh("user");
  write(p / "U" / "thesis.tex", "x");
  write(p / "U" / "sub" / "notes.txt", "y");
  try {
    OutputFolder f(p / "U", "report");
    FAIL("a folder of the user's was taken");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK_MESSAGE(m.find("is not empty and was not written by cmgatlas") != std::string::npos, m);
    CHECK_MESSAGE(m.find("it holds sub, thesis.tex") != std::string::npos, m);
  }
  CHECK(cmgatlas::test::read_text((p / "U" / "thesis.tex").string()) == "x");
  CHECK(fs::exists(p / "U" / "sub" / "notes.txt"));
  CHECK_FALSE(fs::exists(p / "U.lock"));  // refused before the lock: nothing at all was written
  // A file, a link, and another kind's output are refused too.
  write(p / "file", "z");
  CHECK_THROWS_WITH_AS(OutputFolder(p / "file", "map"), doctest::Contains("exists and is not a folder"), InputError);
  fs::create_directory_symlink(p / "U", p / "link");
  CHECK_THROWS_WITH_AS(OutputFolder(p / "link", "map"), doctest::Contains("is a symbolic link"), InputError);
  write_output(p / "M", "map", "map.csv");
  CHECK_THROWS_WITH_AS(OutputFolder(p / "M", "report"), doctest::Contains("holds a cmgatlas map output, not a report"),
                       InputError);
}

TEST_CASE("A missing or empty folder, or one of cmgatlas's own of the same kind, is replaced whole") {
  const fs::path p = fresh("own");
  write_output(p / "R", "report", "index.html");
  CHECK(fs::exists(p / "R" / "index.html"));
  const std::string marker = cmgatlas::test::read_text((p / "R" / kOutputMarker).string());
  CHECK(marker.rfind("cmgatlas output\nkind report\nversion ", 0) == 0);
  CHECK(marker.find("state complete") != std::string::npos);
  write_output(p / "R", "report", "other.html");
  CHECK(fs::exists(p / "R" / "other.html"));
  CHECK_FALSE(fs::exists(p / "R" / "index.html"));
  fs::create_directories(p / "E");
  write_output(p / "E", "map", "map.csv");
  CHECK(fs::exists(p / "E" / "map.csv"));
  // Only the output and its lock remain beside it.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(p)) entries += e.path().filename().string().rfind("R", 0) == 0;
  CHECK(entries == 2);  // R and R.lock
}

TEST_CASE("Siblings that share the output's name as a prefix are never removed") {
  const fs::path p = fresh("siblings");
  write(p / "report.old-backup" / "important.txt", "1");
  write(p / "report.tmp-notes" / "draft.txt", "2");
  write(p / "report.tmp-file.txt", "3");
  write_output(p / "report", "report", "index.html");
  write_output(p / "report", "report", "index.html");
  CHECK(cmgatlas::test::read_text((p / "report.old-backup" / "important.txt").string()) == "1");
  CHECK(cmgatlas::test::read_text((p / "report.tmp-notes" / "draft.txt").string()) == "2");
  CHECK(cmgatlas::test::read_text((p / "report.tmp-file.txt").string()) == "3");
}

TEST_CASE("A dead run's temporary folder is removed, and a live run's is not") {
  const fs::path p = fresh("stale");
  // A run killed while writing: a temporary folder whose marker says "writing" and whose lock nobody holds.
  write(p / "out.tmp-dead01" / kOutputMarker, "cmgatlas output\nkind report\nversion 0\nstate writing\n");
  write(p / "out.tmp-dead01" / "index.html", "half");
  // A live one: its marker locked (as OutputFolder holds it).
  write(p / "out.tmp-live01" / kOutputMarker, "cmgatlas output\nkind report\nversion 0\nstate writing\n");
  const int fd = ::open((p / "out.tmp-live01" / kOutputMarker).c_str(), O_RDWR);
  REQUIRE(fd >= 0);
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  REQUIRE(fcntl(fd, F_OFD_SETLK, &fl) == 0);
  write_output(p / "out", "report", "index.html");
  CHECK_FALSE(fs::exists(p / "out.tmp-dead01"));
  CHECK(fs::exists(p / "out.tmp-live01" / kOutputMarker));
  ::close(fd);
}

TEST_CASE("The output folder may not be, hold or lie inside the cache or the history's folder") {
  const fs::path p = fresh("disjoint");
  CHECK_THROWS_WITH_AS(check_disjoint(p / "C", "--out", p / "C", "--cache"), doctest::Contains("is the --cache folder"),
                       InputError);
  CHECK_THROWS_WITH_AS(check_disjoint(p / "C" / "entries", "--out", p / "C", "--cache"),
                       doctest::Contains("is inside the --cache folder"), InputError);
  CHECK_THROWS_WITH_AS(check_disjoint(p, "--out", p / "C" / "history", "--history"),
                       doctest::Contains("holds the --history folder"), InputError);
  CHECK_THROWS_WITH_AS(check_disjoint(p / "a" / ".." / "C", "--out", p / "C/", "--cache"),
                       doctest::Contains("is the --cache folder"), InputError);
  CHECK_NOTHROW(check_disjoint(p / "Cx", "--out", p / "C", "--cache"));
  // The history's folder may hold the output (a history file beside out/), but not be it.
  CHECK_NOTHROW(check_disjoint(p / "out", "--out", p, "--history", true));
  CHECK_THROWS_AS(check_disjoint(p, "--out", p, "--history", true), InputError);
  CHECK_NOTHROW(check_disjoint(p / "out", "--out", p / "cache", "--cache"));
}

TEST_CASE("An output folder that is never committed leaves no temporary") {
  const fs::path p = fresh("abandoned");
  {
    OutputFolder f(p / "out", "map");
    write(f.dir() / "map.csv", "partial");
    CHECK(fs::exists(f.dir()));
  }
  for (const auto& e : fs::directory_iterator(p)) CHECK(e.path().filename() == "out.lock");
}

TEST_CASE("cmgatlas's own folder that the user added a file to is refused, the file kept") {
  const fs::path p = fresh("added");
  {
    OutputFolder f(p / "R", "report");
    write(f.dir() / "figures" / "envelope.png", "png");
    write(f.dir() / "index.html", "html");
    f.commit();
  }
  write(p / "R" / "figures" / "my_annotated.png", "mine");
  CHECK_THROWS_WITH_AS(OutputFolder(p / "R", "report"),
                       doctest::Contains("is a cmgatlas report output, but holds figures/my_annotated.png"),
                       InputError);
  CHECK(cmgatlas::test::read_text((p / "R" / "figures" / "my_annotated.png").string()) == "mine");
  fs::remove(p / "R" / "figures" / "my_annotated.png");
  CHECK_NOTHROW(write_output(p / "R", "report", "index.html"));  // as cmgatlas left it: replaced
}
