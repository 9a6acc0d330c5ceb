// SPDX-License-Identifier: BSD-3-Clause
// Runs the libFuzzer harness without libFuzzer (any compiler): replays files and directories
// given on the command line (the seed corpus, crash reproducers), and with --random N runs N
// deterministic pseudo-random inputs. An invariant violation aborts, so ctest reports it.
//   TetSpanFuzzReplay Testing/Fuzz/corpus            replay the corpus
//   TetSpanFuzzReplay crash-<sha1>                    reproduce one input
//   TetSpanFuzzReplay --random 300                    300 random inputs (seed 1)
//   TetSpanFuzzReplay --write-seeds DIR 24            write 24 random seeds into DIR
//   TetSpanFuzzReplay --keep-going --save DIR ...     run each input in a child process, report
//                                                    all failures, save failing inputs in DIR
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace
{
std::vector<uint8_t> RandomInput(std::mt19937& rng)
{
  std::uniform_int_distribution<int> len(8, 400), byte(0, 255);
  std::vector<uint8_t> v(static_cast<size_t>(len(rng)));
  for (uint8_t& b : v)
  {
    b = static_cast<uint8_t>(byte(rng));
  }
  return v;
}

bool KeepGoing = false;
std::string SaveDir;
int Failed = 0;

void RunOne(const std::vector<uint8_t>& data, const std::string& name)
{
  if (!KeepGoing)
  {
    LLVMFuzzerTestOneInput(data.data(), data.size());
    return;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0)
  {
    LLVMFuzzerTestOneInput(data.data(), data.size());
    std::fflush(stderr);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
  {
    ++Failed;
    std::fprintf(stderr, "input %s failed\n", name.c_str());
    if (!SaveDir.empty())
    {
      std::filesystem::create_directories(SaveDir);
      std::ofstream out(std::filesystem::path(SaveDir) / name, std::ios::binary);
      out.write(
        reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
    }
  }
}

int RunFile(const std::filesystem::path& p)
{
  std::ifstream f(p, std::ios::binary);
  std::vector<uint8_t> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  RunOne(data, p.filename().string());
  return 1;
}
}

int main(int argc, char** argv)
{
  int runs = 0;
  for (int a = 1; a < argc; ++a)
  {
    if (std::strcmp(argv[a], "--keep-going") == 0)
    {
      KeepGoing = true;
    }
    else if (std::strcmp(argv[a], "--save") == 0 && a + 1 < argc)
    {
      SaveDir = argv[++a];
    }
    else if (std::strcmp(argv[a], "--random") == 0 && a + 1 < argc)
    {
      const int n = std::atoi(argv[++a]);
      std::mt19937 rng(1);
      for (int i = 0; i < n; ++i)
      {
        const std::vector<uint8_t> v = RandomInput(rng);
        char name[32];
        std::snprintf(name, sizeof(name), "random-%04d", i);
        RunOne(v, name);
        ++runs;
      }
    }
    else if (std::strcmp(argv[a], "--write-seeds") == 0 && a + 2 < argc)
    {
      const std::filesystem::path dir = argv[++a];
      const int n = std::atoi(argv[++a]);
      std::filesystem::create_directories(dir);
      std::mt19937 rng(7);
      for (int i = 0; i < n; ++i)
      {
        const std::vector<uint8_t> v = RandomInput(rng);
        char name[32];
        std::snprintf(name, sizeof(name), "seed-%02d", i);
        std::ofstream(dir / name, std::ios::binary)
          .write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size()));
      }
      return 0;
    }
    else if (std::filesystem::is_directory(argv[a]))
    {
      for (const auto& e : std::filesystem::directory_iterator(argv[a]))
      {
        if (e.is_regular_file())
        {
          runs += RunFile(e.path());
        }
      }
    }
    else
    {
      runs += RunFile(argv[a]);
    }
  }
  if (Failed)
  {
    std::printf("TetSpanFuzzReplay: %d inputs, %d violated an invariant\n", runs, Failed);
    return 1;
  }
  std::printf("TetSpanFuzzReplay: %d inputs, all invariants held\n", runs);
  return runs > 0 ? 0 : 1;
}
