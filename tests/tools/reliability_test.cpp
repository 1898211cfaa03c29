// What a careless or hostile user does to the commands that write run directories and files (issue
// 14, items 1-8): the binary end to end, each case with the exit code and the message it gives and
// what it leaves on disk. Cases specific to one reader live in its own test (rollout, scenarios).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/file_io.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;

class ReliabilityTest : public test::CommandTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    // Navigation with a 2-episode training that writes its checkpoint, log and policy quickly.
    Write("tiny.yaml",
          test::BaseScenario("navigation.yaml") +
              "name: tiny\nagent: {algorithm: td3}\n"
              "training: {max_episodes: 2, batch_size: 64, eval_every: 0, checkpoint_every: 1}\n");
  }

  // Runs `script` with bash in the test directory ($RLNAV is the binary) and returns its exit code.
  int Bash(const std::string& script) {
    WriteFileAtomically(dir_ / "script.sh", "RLNAV='" + std::string(RLNAV_BINARY) + "'\n" + script);
    const std::string command = "cd '" + dir_.string() + "' && bash script.sh > bash_out.txt 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::vector<std::string> Entries(const fs::path& dir) const {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // The files of `dir` and below whose name says they are a temporary of an atomic write.
  int Temporaries(const fs::path& dir) const {
    int n = 0;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
      if (e.path().filename().string().find(".tmp") != std::string::npos) ++n;
    }
    return n;
  }

  // A pid that no longer runs: a child that has exited and been reaped.
  static std::string DeadPid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    return std::to_string(child);
  }
};

// --- item 4: run directories are never overwritten silently, and are locked while written ---

TEST_F(ReliabilityTest, EvalRefusesAnEarlierRunUnlessForced) {
  ASSERT_EQ(Run("eval navigation --policy go-to-goal --episodes 1 --no-images --out e").code, 0);
  const std::string metrics = ReadTextFile(dir_ / "e" / "metrics.json");
  WriteFileAtomically(dir_ / "e" / "notes.txt", "mine\n");
  CommandResult again = Run("eval navigation --policy go-to-goal --episodes 2 --no-images --out e");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("rlnav: error: --out: 'e' already holds files; choose another "
                           "directory or pass --force to replace the run in it"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(ReadTextFile(dir_ / "e" / "metrics.json"), metrics);
  again = Run("eval navigation --policy go-to-goal --episodes 2 --no-images --out e --force");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(ReadMetricsJson(dir_ / "e" / "metrics.json").episodes, 2);
  EXPECT_EQ(ReadTextFile(dir_ / "e" / "notes.txt"), "mine\n");  // not an output: kept
}

TEST_F(ReliabilityTest, TrainRefusesAnEarlierRunUnlessForcedOrResumed) {
  ASSERT_EQ(Run("train tiny.yaml --out t --quiet").code, 0);
  const std::string summary = ReadTextFile(dir_ / "t" / "summary.json");
  CommandResult again = Run("train tiny.yaml --out t --quiet");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--out: 't' already holds files"), std::string::npos) << again.err;
  EXPECT_EQ(ReadTextFile(dir_ / "t" / "summary.json"), summary);
  again = Run("train tiny.yaml --out t --quiet --resume t/checkpoint.rlckpt --max-episodes 3");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(ReadTextFile(dir_ / "t" / "summary.json").find("\"episodes\": 3,"), std::string::npos);
  again = Run("train tiny.yaml --out t --quiet --force --resume t/checkpoint.rlckpt");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--force and --resume exclude each other"), std::string::npos)
      << again.err;
  again = Run("train tiny.yaml --out t --quiet --force");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(ReadTextFile(dir_ / "t" / "summary.json").find("\"episodes\": 2,"), std::string::npos);
}

TEST_F(ReliabilityTest, AnEmptyOrFileOutIsAnInputError) {
  const std::vector<std::string> before = Entries(dir_);
  for (const char* command : {"eval navigation --policy go-to-goal --episodes 1 --out ''",
                              "train tiny.yaml --quiet --out ''"}) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_NE(r.err.find("--out: expected a directory, got an empty path"), std::string::npos)
        << r.err;
  }
  std::vector<std::string> after = Entries(dir_);
  std::erase_if(after, [](const std::string& n) { return n.ends_with(".txt"); });
  std::vector<std::string> expected = before;
  std::erase_if(expected, [](const std::string& n) { return n.ends_with(".txt"); });
  EXPECT_EQ(after, expected) << "something was written into the working directory";

  WriteFileAtomically(dir_ / "f", "x");
  for (const char* command : {"eval navigation --policy go-to-goal --episodes 1 --out f",
                              "train tiny.yaml --quiet --out f", "run navigation --out f"}) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_NE(r.err.find("--out: 'f' exists and is not a directory"), std::string::npos) << r.err;
  }
  EXPECT_EQ(ReadTextFile(dir_ / "f"), "x");
}

TEST_F(ReliabilityTest, ACorruptedCheckpointToResumeExitsTwo) {
  WriteFileAtomically(dir_ / "bad.rlckpt", "RLNAVCKP garbage");
  const CommandResult r = RunExpecting(2, "train tiny.yaml --quiet --out t --resume bad.rlckpt");
  EXPECT_NE(r.err.find("rlnav: error: --resume: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.rlckpt"), std::string::npos) << r.err;
}

TEST_F(ReliabilityTest, ADirectoryAnotherCommandWritesIsRefused) {
  fs::create_directories(dir_ / "busy");
  const int fd = ::open((dir_ / "busy").c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running `rlnav run|eval|train` holds it
  for (const char* command :
       {"eval navigation --policy go-to-goal --episodes 1 --out busy",
        "run navigation --episodes 1 --out busy --force", "train tiny.yaml --quiet --out busy"}) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_NE(r.err.find("--out: 'busy' is in use: another rlnav process is writing into it"),
              std::string::npos)
        << r.err;
  }
  EXPECT_TRUE(Entries(dir_ / "busy").empty());
  ::close(fd);
  EXPECT_EQ(Run("eval navigation --policy go-to-goal --episodes 1 --no-images --out busy").code, 0);
}

// Issue 14 item 1 for every command that writes a file: a FIFO is refused (exit 2) before the
// command does its work, and stays a FIFO.
TEST_F(ReliabilityTest, EveryFileWriterRefusesAFifo) {
  ASSERT_EQ(Run("eval navigation --policy go-to-goal --episodes 1 --no-images --out e").code, 0);
  ASSERT_EQ(Run("encoder dataset --samples 10 --out data.csv").code, 0);
  for (const char* name : {"p.png", "m.json", "d.csv", "v.avi", "n.rlnn", "t.policy"}) {
    ASSERT_EQ(::mkfifo((dir_ / name).c_str(), 0600), 0) << name;
  }
  const char* commands[] = {
      "plot trajectory e/episodes/ep000 --out p.png",
      "metrics e/episodes/ep000 --out m.json",
      "encoder dataset --samples 10 --out d.csv",
      "video e/episodes/ep000 --out v.avi",
      "encoder train --data data.csv --out n.rlnn",
      "train tiny.yaml --quiet --model t.policy --out t",
  };
  for (const char* command : commands) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_NE(r.err.find("is a FIFO, not a regular file; refusing to replace it"),
              std::string::npos)
        << command << "\n"
        << r.err;
  }
  for (const char* name : {"p.png", "m.json", "d.csv", "v.avi", "n.rlnn", "t.policy"}) {
    EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir_ / name))) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "t"));
}

// --- item 7: debris ---

TEST_F(ReliabilityTest, TheTemporariesOfAKilledWriterAreRemovedOnTheNextStart) {
  fs::create_directories(dir_ / "e");
  const std::string dead = DeadPid();
  WriteFileAtomically(dir_ / "e" / (".metrics.json." + dead + ".0.tmp"), std::string(5000, 'x'));
  // A record directory being written when its writer was killed (records appear whole or not).
  fs::create_directories(dir_ / "e" / "episodes" / (".ep000." + dead + ".3.tmp"));
  WriteFileAtomically(dir_ / "e" / "episodes" / (".ep000." + dead + ".3.tmp") / "episode.csv", "x");
  const CommandResult r =
      Run("eval navigation --policy go-to-goal --episodes 1 --no-images --out e");
  ASSERT_EQ(r.code, 0) << r.err;  // the directory held only debris: not an earlier run
  EXPECT_EQ(Temporaries(dir_ / "e"), 0);
  EXPECT_EQ(Entries(dir_ / "e" / "episodes"), std::vector<std::string>{"ep000"});

  // A checkpoint's temporary next to the checkpoint of a run that is resumed.
  ASSERT_EQ(Run("train tiny.yaml --out t --quiet").code, 0);
  WriteFileAtomically(dir_ / "t" / (".checkpoint.rlckpt." + dead + ".7.tmp"), "partial");
  ASSERT_EQ(Run("train tiny.yaml --out t --quiet --resume t/checkpoint.rlckpt").code, 0);
  EXPECT_EQ(Temporaries(dir_ / "t"), 0);

  // Beside an output file (what fault_injection.py found after killing `encoder train`): the
  // next writer into that directory removes a dead writer's temporaries, not a live one's.
  fs::create_directories(dir_ / "models");
  const std::string live = std::to_string(::getpid());
  WriteFileAtomically(dir_ / "models" / (".log.csv." + dead + ".5.tmp"), "epoch\n1");
  WriteFileAtomically(dir_ / "models" / (".other.rlnn." + live + ".2.tmp"), "in progress");
  ASSERT_EQ(Run("encoder dataset --samples 200 --out models/d.csv").code, 0);
  EXPECT_EQ(Entries(dir_ / "models"),
            (std::vector<std::string>{".other.rlnn." + live + ".2.tmp", "d.csv"}));
}

TEST_F(ReliabilityTest, InputErrorsLeaveNoOutputDirectory) {
  const char* commands[] = {
      "eval navigation --policy nothing.policy --out out/a",
      "eval navigation --policy go-to-goal --episodes 0 --out out/a",
      "train tiny.yaml --quiet --actor-lr nan --out out/a",
      "train tiny.yaml --quiet --resume missing.rlckpt --out out/a",
      "run navigation --episodes 0 --out out/a",
      "run navigation --policy nothing.policy --out out/a",
  };
  for (const char* command : commands) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_FALSE(fs::exists(dir_ / "out")) << command;
  }
}

// --- item 7: Ctrl-C ---

// SIGINT once `episodes/ep002` exists (run, eval): the episode in progress is
// finished and recorded, metrics cover exactly the recorded episodes, exit 130, no temporaries.
TEST_F(ReliabilityTest, SigintFinishesTheRecordWritesTheMetricsAndExits130) {
  struct Case {
    const char* command;
    const char* records;
  };
  for (const Case c :
       {Case{"run navigation --policy go-to-goal --episodes 10000 --out o", "o/episodes"},
        Case{"eval navigation --policy go-to-goal --episodes 10000 --out o", "o/episodes"}}) {
    SCOPED_TRACE(c.command);
    fs::remove_all(dir_ / "o");
    const int code = Bash(std::string("\"$RLNAV\" ") + c.command +
                          " 2> err.txt &\npid=$!\n"
                          "for i in $(seq 1 600); do [ -d " +
                          c.records +
                          "/ep002 ] && break; sleep 0.05; done\n"
                          "kill -INT $pid\nwait $pid\n");
    EXPECT_EQ(code, 130) << ReadTextFile(dir_ / "err.txt");
    const std::string err = ReadTextFile(dir_ / "err.txt");
    EXPECT_NE(err.find("rlnav: interrupted: "), std::string::npos) << err;
    EXPECT_NE(err.find("SIGINT after "), std::string::npos) << err;
    const int recorded = static_cast<int>(Entries(dir_ / c.records).size());
    EXPECT_GE(recorded, 3);
    EXPECT_LT(recorded, 10000);
    EXPECT_EQ(ReadMetricsJson(dir_ / "o" / "metrics.json").episodes, recorded);
    EXPECT_NE(ReadTextFile(dir_ / "o" / "metrics.md").find("nterrupted by SIGINT"),
              std::string::npos);
    EXPECT_TRUE(fs::exists(dir_ / "o" / "trajectory.png"));
    EXPECT_EQ(Temporaries(dir_ / "o"), 0);
  }
}

TEST_F(ReliabilityTest, TrainExits130AfterSigintWithItsCheckpoint) {
  const int code = Bash(
      "\"$RLNAV\" train tiny.yaml --quiet --max-episodes 100000 --out t 2> err.txt &\npid=$!\n"
      "for i in $(seq 1 600); do [ -f t/checkpoint.rlckpt ] && break; sleep 0.05; done\n"
      "kill -INT $pid\nwait $pid\n");
  EXPECT_EQ(code, 130) << ReadTextFile(dir_ / "err.txt");
  EXPECT_NE(ReadTextFile(dir_ / "err.txt").find("train: SIGINT after "), std::string::npos);
  EXPECT_NE(ReadTextFile(dir_ / "t" / "summary.json").find("\"outcome\": \"interrupted\""),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "t" / "tiny_td3.policy"));
  EXPECT_EQ(Temporaries(dir_ / "t"), 0);
  // The checkpoint it wrote on the signal resumes.
  EXPECT_EQ(
      Run("train tiny.yaml --quiet --out t --resume t/checkpoint.rlckpt --max-episodes 1").code, 0);
}

TEST_F(ReliabilityTest, EncoderTrainExits130AfterSigintWithTheModelOfTheCompletedEpochs) {
  ASSERT_EQ(Run("encoder dataset --samples 3000 --seed 5 --out d.csv").code, 0);
  const int code = Bash(
      "\"$RLNAV\" encoder train --data d.csv --epochs 100000 --out m.rlnn --log log.csv "
      "> out.txt 2> err.txt &\npid=$!\n"
      "for i in $(seq 1 600); do [ -f log.csv ] && break; sleep 0.05; done\n"
      "kill -INT $pid\nwait $pid\n");
  EXPECT_EQ(code, 130) << ReadTextFile(dir_ / "err.txt");
  const std::string err = ReadTextFile(dir_ / "err.txt");
  const std::string said = "encoder train: SIGINT after ";
  const std::size_t at = err.find(said);
  ASSERT_NE(at, std::string::npos) << err;
  const int epochs = std::stoi(err.substr(at + said.size()));
  EXPECT_GE(epochs, 1);
  EXPECT_LT(epochs, 100000);
  EXPECT_NE(err.find(" of 100000 epochs; the model of those epochs is written to m.rlnn"),
            std::string::npos)
      << err;
  // The log holds exactly the epochs completed, and the model is whole: it loads and scores.
  const std::string log = ReadTextFile(dir_ / "log.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), epochs + 1) << log;
  EXPECT_EQ(Run("encoder eval --model m.rlnn --data d.csv").code, 0);
  EXPECT_EQ(Temporaries(dir_), 0);
}

// --- item 5: nonsense values, each refused naming the flag, exit 2 ---

TEST_F(ReliabilityTest, NonsenseFlagValuesExitTwoNamingTheFlag) {
  struct Case {
    const char* command;
    const char* message;
  };
  const Case cases[] = {
      {"eval navigation --policy go-to-goal --episodes 0 --out e",
       "--episodes: expected 1 to 10000, got 0"},
      {"eval navigation --policy go-to-goal --episodes -5 --out e",
       "--episodes: expected 1 to 10000, got -5"},
      {"run navigation --episodes 1000000000 --out r",
       "--episodes: expected 1 to 10000, got 1000000000"},
      {"run navigation --episodes -1 --out r", "--episodes: expected 1 to 10000, got -1"},
      {"train tiny.yaml --actor-lr nan --out t",
       "--actor-lr: agent.sac.actor_learning_rate: expected a finite value > 0, got nan"},
      {"train tiny.yaml --actor-lr -1 --out t",
       "--actor-lr: agent.sac.actor_learning_rate: expected a finite value > 0, got -1"},
      {"train tiny.yaml --critic-lr 0 --out t",
       "--critic-lr: agent.sac.critic_learning_rate: expected a finite value > 0, got 0"},
      {"train tiny.yaml --stop-score nan --out t",
       "--stop-score: training.stop_score: expected a finite value, got nan"},
      {"train tiny.yaml --threads 3 --out t",
       "--threads: training.update_threads: expected <= 2, got 3"},
      {"train tiny.yaml --batch 0 --out t", "--batch: training.batch_size: expected >= 1, got 0"},
      {"train tiny.yaml --n-step 5000 --out t",
       "--n-step: training.n_step: expected <= 1000, got 5000"},
      {"train tiny.yaml --model /dev/null --out t",
       "/dev/null: is a character device, not a regular file; refusing to replace it"},
  };
  for (const Case& c : cases) {
    const CommandResult r = RunExpecting(2, c.command);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.command << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "e"));
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  EXPECT_FALSE(fs::exists(dir_ / "t"));
}

TEST_F(ReliabilityTest, StartsFilesAreHeldToTheWorkspaceAndTheObstacles) {
  WriteFileAtomically(dir_ / "outside.csv", "0.5,0,0\n3,0,0\n");
  CommandResult r = Run("eval navigation --policy go-to-goal --seeds outside.csv --out e");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside.csv:2: expected a finite pose inside the workspace (|x| < 2.5, "
                       "|y| < 2.5), got [3, 0, 0]"),
            std::string::npos)
      << r.err;
  // leader_train: Table 4.7's obstacle 0 is a circle at (-4, 2) of radius 0.75.
  WriteFileAtomically(dir_ / "inside.csv", "-4,2.2,0\n");
  r = Run("eval leader_train --policy apf --seeds inside.csv --out e");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("inside.csv:1: expected a start clear of the obstacles, got [-4, 2.2, 0], "
                       "which overlaps obstacles[0]"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "e"));
  // A spreadsheet's byte order mark is accepted.
  WriteFileAtomically(dir_ / "bom.csv",
                      "\xEF\xBB\xBF"
                      "0.5,0.5,0\n");
  r = Run("eval navigation --policy go-to-goal --seeds bom.csv --no-images --out e");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadMetricsJson(dir_ / "e" / "metrics.json").episodes, 1);
}

// Issue 29: `--seeds` given a binary file echoed 4 KB of raw bytes to the terminal, and so did the
// CSV readers (ACTIONS.csv, training logs, encoder datasets). What a file holds is quoted as a
// short excerpt with the bytes that are not printable escaped (rlnav::QuoteExcerpt).
TEST_F(ReliabilityTest, ABinaryInputIsQuotedAsAShortPrintableExcerpt) {
  std::string binary;
  for (int i = 0; binary.size() < 4096; ++i) {
    const auto byte = static_cast<char>((i * 151 + 7) % 256);
    if (byte != '\n' && byte != '\r' && byte != ',' && byte != '#') binary += byte;
  }
  WriteFileAtomically(dir_ / "binary.dat", binary);
  Write("world.yaml", "robots:\n  - {name: a, pose: [0, 0, 0]}\n");
  for (const char* command :
       {"eval navigation --policy go-to-goal --seeds binary.dat --out e",
        "rollout --world world.yaml --actions binary.dat --out t.csv",
        "plot training binary.dat --out p.png", "encoder train --data binary.dat --out m.rlnn"}) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_LT(r.err.size(), 400u) << command << "\n" << r.err;
    EXPECT_TRUE(std::all_of(r.err.begin(), r.err.end(),
                            [](char c) { return c == '\n' || (c >= ' ' && c <= '~'); }))
        << command << "\n"
        << r.err;
  }
  const CommandResult seeds = Run("eval navigation --policy go-to-goal --seeds binary.dat --out e");
  EXPECT_NE(seeds.err.find("binary.dat:1: expected a number, got '\\x07\\x9e"), std::string::npos)
      << seeds.err;
  EXPECT_NE(seeds.err.find("'... (4096 bytes)"), std::string::npos) << seeds.err;
  EXPECT_FALSE(fs::exists(dir_ / "e"));
}

// Issue 14 item 8: `start_radius: .inf` loaded and failed at run time without a file or line.
TEST_F(ReliabilityTest, AnInfiniteStartRadiusNamesFileLineAndKey) {
  Write("inf.yaml", test::BaseScenario("navigation.yaml") + "config:\n  start_radius: .inf\n");
  for (const char* command : {"check inf.yaml", "run inf.yaml --out r"}) {
    const CommandResult r = RunExpecting(2, command);
    EXPECT_NE(r.err.find("inf.yaml:3:17: config.start_radius: expected 0 < value < 2.5"),
              std::string::npos)
        << r.err;
  }
}

// --- item 8: consistent errors ---

TEST_F(ReliabilityTest, AnUnknownCommandSuggestsTheNearest) {
  CommandResult r = Run("runn navigation");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rlnav: error: unknown command 'runn' for 'rlnav'; did you mean 'run'?"),
            std::string::npos)
      << r.err;
  r = Run("plot trajectori a --out b.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown command 'trajectori' for 'rlnav plot'; did you mean "
                       "'trajectory'?"),
            std::string::npos)
      << r.err;
  r = Run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown command 'frobnicate' for 'rlnav' (commands: fidelity, rollout, "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Run("check navigation").code, 0);  // known commands and their arguments are untouched
}

TEST_F(ReliabilityTest, ARecordClaimingMoreStepsThanItsFilesHoldIsAnInputError) {
  ASSERT_EQ(Run("eval navigation --policy go-to-goal --episodes 1 --no-images --out e").code, 0);
  // An episode.csv that claims 10^15 steps: the reader used to reserve them before reading any
  // (out of memory); now they are held to what robots.csv can hold first.
  const fs::path record = dir_ / "e" / "episodes" / "ep000";
  std::string episode = ReadTextFile(record / "episode.csv");
  const std::size_t row = episode.find('\n') + 1;
  std::vector<std::string> fields;
  std::string line = episode.substr(row, episode.find('\n', row) - row);
  for (std::size_t p = 0; p <= line.size();) {
    const std::size_t comma = std::min(line.find(',', p), line.size());
    fields.push_back(line.substr(p, comma - p));
    p = comma + 1;
  }
  fields[3] = "1000000000000000";
  std::string joined;
  for (const std::string& f : fields)
    joined += (joined.empty() ? "" : ",") + f;
  WriteFileAtomically(record / "episode.csv", episode.substr(0, row) + joined + "\n");
  const std::string robots_bytes = std::to_string(fs::file_size(record / "robots.csv"));
  const CommandResult r = Run("metrics e/episodes/ep000 --out m.json");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("episode.csv:2: steps: expected at most "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" steps (robots.csv holds " + robots_bytes +
                       " bytes, at least 20 a step), got 1000000000000000"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

TEST_F(ReliabilityTest, RunningOutOfMemoryIsAClearFailure) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer needs terabytes of address space for its shadow memory, so "
                  "the address-space limit that makes an allocation fail here cannot be set";
#endif
  // 10^8 samples of 30 doubles (24 GB) in an address space limited to 2 GB: std::bad_alloc.
  const int code = Bash(
      "ulimit -v 2000000\n\"$RLNAV\" encoder dataset --samples 100000000 --out d.csv "
      "2> err.txt\n");
  const std::string err = ReadTextFile(dir_ / "err.txt");
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("rlnav: failure: out of memory (a memory allocation failed)"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("std::bad_alloc\n"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "d.csv"));
}

// --- item 3: a failed write is an error with its reason and leaves nothing under the final name
// (the file size limit stands in for a full disk: writes past it fail as on a full one) ---

TEST_F(ReliabilityTest, AVideoOrImageThatCannotBeWrittenWholeFailsWithTheReason) {
  ASSERT_EQ(Run("eval navigation --policy go-to-goal --episodes 1 --no-images --out e").code, 0);
  for (const char* command :
       {"video e/episodes/ep000 --out v.avi", "plot trajectory e/episodes/ep000 --out p.png"}) {
    SCOPED_TRACE(command);
    const int code =
        Bash(std::string("trap '' XFSZ\nulimit -f 16\n\"$RLNAV\" ") + command + " 2> err.txt\n");
    const std::string err = ReadTextFile(dir_ / "err.txt");
    EXPECT_EQ(code, 1) << err;
    EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "v.avi"));
  EXPECT_FALSE(fs::exists(dir_ / "p.png"));
  EXPECT_EQ(Temporaries(dir_), 0);
  // Without the limit both are written.
  EXPECT_EQ(Run("video e/episodes/ep000 --out v.avi").code, 0);
  EXPECT_EQ(Run("plot trajectory e/episodes/ep000 --out p.png").code, 0);
  const CommandResult fps = Run("video e/episodes/ep000 --fps 1e9 --out w.avi");
  EXPECT_EQ(fps.code, 2);
  EXPECT_NE(fps.err.find("--fps: expected 0 < fps <= 240, got 1e+09"), std::string::npos)
      << fps.err;
  EXPECT_FALSE(fs::exists(dir_ / "w.avi"));
}

}  // namespace
}  // namespace rlnav
