// rlnav: the command line of the library. Exit codes: 0 success, 2 bad input, 1 failure, 130 (128
// + signal) when SIGINT or SIGTERM stopped a command after it wrote what completed.
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "interrupt.h"

namespace {

// Levenshtein distance, for suggesting the subcommand a typo meant.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Where the command line names a subcommand that does not exist (rlnav runn, rlnav plot traj),
// the message naming it and the nearest one; empty if every word is known.
std::string UnknownSubcommand(CLI::App& app, int argc, char** argv) {
  CLI::App* current = &app;
  std::string path = "rlnav";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word.front() == '-') return "";
    const std::vector<CLI::App*> subcommands =
        current->get_subcommands([](CLI::App*) { return true; });
    if (subcommands.empty()) return "";
    CLI::App* match = nullptr;
    CLI::App* nearest = nullptr;
    std::size_t best = std::string::npos;
    std::string names;
    for (CLI::App* sub : subcommands) {
      if (sub->get_name() == word) match = sub;
      const std::size_t d = EditDistance(word, sub->get_name());
      if (d < best) {
        best = d;
        nearest = sub;
      }
      if (!names.empty()) names += ", ";
      names += sub->get_name();
    }
    if (match != nullptr) {
      current = match;
      path += " " + word;
      continue;
    }
    if (current->get_require_subcommand_min() == 0) return "";  // a positional argument
    std::string message = "unknown command '" + word + "' for '" + path + "'";
    if (nearest != nullptr && best <= std::max<std::size_t>(2, word.size() / 3)) {
      message += "; did you mean '" + nearest->get_name() + "'?";
    } else {
      message += " (commands: " + names + ")";
    }
    return message;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rlnav: physics-backed gym environments for mobile-robot navigation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rlnav 0.1.0");
  rlnav::tools::RegisterFidelity(app);
  rlnav::tools::RegisterRollout(app);
  rlnav::tools::RegisterTrain(app);
  rlnav::tools::RegisterEval(app);
  rlnav::tools::RegisterRun(app);
  rlnav::tools::RegisterEncoder(app);
  rlnav::tools::RegisterCheck(app);
  rlnav::tools::RegisterBench(app);
  rlnav::tools::RegisterPlot(app);
  rlnav::tools::RegisterVideo(app);
  rlnav::tools::RegisterMetrics(app);

  if (const std::string unknown = UnknownSubcommand(app, argc, argv); !unknown.empty()) {
    std::cerr << "rlnav: error: " << unknown << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const rlnav::tools::UsageError& e) {
    std::cerr << "rlnav: error: " << e.what() << "\n";
    return 2;
  } catch (const rlnav::tools::Interrupted& e) {
    std::cerr << "rlnav: interrupted: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const std::invalid_argument& e) {
    std::cerr << "rlnav: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "rlnav: failure: out of memory (a memory allocation failed); the input asks for "
                 "more than this machine has, or another process holds the memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rlnav: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
