// Temporaries are named by process and machine, so that the nodes of a render farm writing into
// one shared folder never take each other's half-written frames for a killed run's leftovers.
#include "io/output_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;

class OutputFile : public flurry::test::TempDirTest {};

// A pid that no process has: a child's, after it has exited and been reaped.
pid_t deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

TEST_F(OutputFile, OnlyThisMachinesTemporariesOfDeadProcessesAreStale) {
  const std::string name = flurry::io::temporaryName("x", ".tmp-");
  const std::string host = name.substr(name.rfind('.') + 1);
  ASSERT_EQ(name, "x.tmp-" + std::to_string(getpid()) + "." + host);
  const std::string dead = std::to_string(deadPid());
  for (const std::string& f :
       {"a.png.tmp-" + dead + "." + host, "b.png.tmp-" + dead, "c.gif.spool-" + dead + "." + host,
        "d.png.tmp-" + dead + ".another-node",
        "e.png.tmp-" + std::to_string(getpid()) + "." + host})
    std::ofstream(dir_ / f) << "half a file";
  EXPECT_EQ(flurry::io::removeStaleTemporaries(dir_.string()), 3);
  EXPECT_FALSE(fs::exists(dir_ / ("a.png.tmp-" + dead + "." + host)));
  EXPECT_FALSE(fs::exists(dir_ / ("b.png.tmp-" + dead)));  // the names before hosts were added
  EXPECT_TRUE(fs::exists(dir_ / ("d.png.tmp-" + dead + ".another-node")));
  EXPECT_TRUE(fs::exists(dir_ / ("e.png.tmp-" + std::to_string(getpid()) + "." + host)));
}

}  // namespace
