// core/temporaries.h and core/memory_budget.h: what the interrupt test (tests/e2e/interrupt.sh)
// cannot make certain by timing: a signal that lands while a temporary exists removes it.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/memory_budget.h"
#include "core/temporaries.h"

namespace fs = std::filesystem;
using namespace wrinkle;

namespace {

fs::path scratchDir() {
  const fs::path dir = fs::temp_directory_path() / ("wrinkle-temporaries-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// Runs `body` in a child process; returns its wait status.
template <class Body>
int inChild(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST(Temporaries, SigintRemovesTheRegisteredFilesAndEndsByTheSignal) {
  const fs::path dir = scratchDir();
  const fs::path file = temporaryPath(dir / "out.png"), folder = temporaryPath(dir / "pieces");
  const int status = inChild([&] {
    installInterruptHandler();
    Temporary f(file), d(folder);
    std::ofstream(file) << "half an image";
    fs::create_directory(folder);
    Temporary inner(folder / "a.bin");
    std::ofstream(folder / "a.bin") << "x";
    ::raise(SIGINT);
    ::_exit(3);  // not reached: the handler re-raises with the default action
  });
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(folder));
  fs::remove_all(dir);
}

TEST(Temporaries, DeferringRunOnlyRecordsTheFirstSignal) {
  const fs::path dir = scratchDir();
  const fs::path file = temporaryPath(dir / "report.html");
  const int status = inChild([&] {
    installInterruptHandler(/*defer=*/true);
    Temporary f(file);
    std::ofstream(file) << "report";
    ::raise(SIGINT);
    if (interruptRequested() != SIGINT || !fs::exists(file)) ::_exit(4);
    ::raise(SIGINT);  // the second ends it, removing the temporary
    ::_exit(5);
  });
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_FALSE(fs::exists(file));
  fs::remove_all(dir);
}

TEST(Temporaries, StaleOnesOfDeadProcessesAreRemovedLiveOnesKept) {
  const fs::path dir = scratchDir();
  pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const fs::path stale = dir / (".out.wrinkle-tmp-" + std::to_string(dead) + "-0.png");
  const fs::path live = temporaryPath(dir / "out.png");  // this process's
  const fs::path user = dir / ".hidden-file-of-the-user";
  for (const fs::path& p : {stale, live, user}) std::ofstream(p) << "x";
  removeStaleTemporaries(dir);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(user));
  fs::remove_all(dir);
}

TEST(MemoryBudget, SizesAsUsersTypeThem) {
  EXPECT_EQ(parseByteSize("512MiB"), std::uint64_t{512} << 20);
  EXPECT_EQ(parseByteSize("512mb"), std::uint64_t{512} << 20);
  EXPECT_EQ(parseByteSize("1.5GiB"), std::uint64_t{3} << 29);
  EXPECT_EQ(parseByteSize("1000"), 1000u);
  EXPECT_TRUE(parseByteSize("50%").has_value());
  for (const char* bad : {"", "0", "-1GiB", "lots", "1XB", "nan", "inf", "1e30", "101%", "GiB"})
    EXPECT_FALSE(parseByteSize(bad).has_value()) << bad;
}

TEST(MemoryBudget, ClaimsPastTheBudgetAreRefusedNamingIt) {
  setMemoryBudget(std::uint64_t{64} << 20);
  EXPECT_TRUE(checkMemoryClaim("x", std::uint64_t{64} << 20).ok());
  const Status s = checkMemoryClaim("images[0]", std::uint64_t{65} << 20);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("images[0]: 65 MiB is more than the memory budget of 64 MiB"), std::string::npos)
      << s.error().message;
  setMemoryBudget(0);
  EXPECT_GT(memoryBudget(), std::uint64_t{64} << 20);  // half the machine's, back again
}
