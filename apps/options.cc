#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "commands.h"
#include "image/image_io.h"

namespace depth_hints::cli {
namespace {

// Edit distance with insertions, deletions, substitutions and swaps of two neighbours (the
// usual typos), each costing 1.
size_t TypoDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitute = d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, substitute});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

// The long option names (with "--") of a command; hidden aliases (options without a help group,
// kept for old command lines) only when asked, so that no suggestion names one.
std::vector<std::string> LongOptionNames(const CLI::App& command, bool include_hidden) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    if (!include_hidden && option->get_group().empty()) continue;
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  return names;
}

std::vector<std::string> CommandNames(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    names.push_back(command->get_name());
  }
  return names;
}

// For a first word that is no command (a typo of one, say): the message naming the commands and
// the likely intended one; nullopt for an option or a command.
std::optional<std::string> UnknownCommandMessage(CLI::App& app, int argc, char** argv) {
  const std::string program = std::filesystem::path(argv[0]).filename().string();
  const std::vector<std::string> commands = CommandNames(app);
  const std::string first = argc > 1 ? argv[1] : "";
  if (first.empty() || first[0] == '-' ||
      std::find(commands.begin(), commands.end(), first) != commands.end()) {
    return std::nullopt;
  }
  const std::optional<std::string> nearest = NearestName(first, commands);
  return fmt::format("unknown command '{}'{}; the commands are: {} ('{} --help' says more)", first,
                     nearest ? fmt::format(" (did you mean '{}'?)", *nearest) : "",
                     fmt::join(commands, ", "), program);
}

// One message for a command line CLI11 refused: what is wrong, the likely intended name for a
// misspelt command or option, and where the help is.
std::string UsageErrorMessage(CLI::App& app, int argc, char** argv, const CLI::ParseError& error) {
  const std::string program = std::filesystem::path(argv[0]).filename().string();
  if (std::optional<std::string> unknown = UnknownCommandMessage(app, argc, argv)) {
    return *unknown;
  }
  const std::string first = argc > 1 ? argv[1] : "";
  CLI::App* command = first.empty() ? nullptr : app.get_subcommand(first);
  std::string message = error.what();
  if (command != nullptr) {
    const std::vector<std::string> known = LongOptionNames(*command, /*include_hidden=*/true);
    const std::vector<std::string> suggestible = LongOptionNames(*command, false);
    std::vector<std::string> unknown;
    for (int i = 2; i < argc; ++i) {
      const std::string_view arg = argv[i];
      if (arg.size() < 3 || arg.substr(0, 2) != "--") continue;
      const std::string name(arg.substr(0, arg.find('=')));
      if (std::find(known.begin(), known.end(), name) != known.end() || name == "--help") continue;
      const std::optional<std::string> nearest = NearestName(name, suggestible);
      unknown.push_back(fmt::format("'{}'{}", name,
                                    nearest ? fmt::format(" (did you mean '{}'?)", *nearest) : ""));
    }
    if (!unknown.empty()) {
      message = fmt::format("{} does not take the option{} {}", first,
                            unknown.size() > 1 ? "s" : "", fmt::join(unknown, ", "));
    }
  }
  return fmt::format("{}\nrun '{} {}--help' for the options", message, program,
                     command ? first + " " : "");
}

}  // namespace

std::optional<std::string> NearestName(const std::string& word,
                                       const std::vector<std::string>& names) {
  const size_t allowed = std::clamp<size_t>(word.size() / 3, 1, 3);
  std::optional<std::string> nearest;
  size_t best = allowed + 1;
  for (const std::string& name : names) {
    const size_t distance = TypoDistance(word, name);
    if (distance < best) {
      best = distance;
      nearest = name;
    }
  }
  return nearest;
}

int RunCommandLine(CLI::App& app, int argc, char** argv, const int& status) {
  const std::string program = std::filesystem::path(argv[0]).filename().string();
  // Before CLI11 parses: it would answer `genrate --help` with the top-level help and status 0.
  if (std::optional<std::string> unknown = UnknownCommandMessage(app, argc, argv)) {
    fmt::print(stderr, "{}: error: {}\n", program, *unknown);
    return kExitError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version arrive as "errors" with a success status.
    if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(error);
    fmt::print(stderr, "{}: error: {}\n", program, UsageErrorMessage(app, argc, argv, error));
    return kExitError;
  } catch (const std::exception& error) {
    fmt::print(stderr, "{}: error: {}\n", program, error.what());
    return kExitError;
  }
  return status;
}

std::string ExitStatusHelp() {
  return "Exit status: 0 all done; 1 nothing or not all done (bad options, unreadable input, I/O "
         "error: one message names the file); 3 the job ran but some images failed (each named "
         "in the summary); 75 stopped by a signal (SIGINT, SIGTERM, SIGHUP, SIGUSR1; twice: at "
         "once), run the same command again to resume; verify: 4 incomplete, 5 damaged, 6 does "
         "not match the split.\n";
}

CLI::Validator CountOrZero(const std::string& zero_means) {
  return CLI::Validator(
      [zero_means](std::string& text) -> std::string {
        long long value = 0;
        char rest = 0;
        if (std::sscanf(text.c_str(), "%lld%c", &value, &rest) != 1 || value < 0) {
          return fmt::format("'{}' is not a count: give 0 ({}) or a positive whole number", text,
                             zero_means);
        }
        return {};
      },
      "COUNT", "CountOrZero");
}

CLI::Validator InExistingFolder() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        const std::filesystem::path folder = std::filesystem::path(path).parent_path();
        if (folder.empty()) return {};
        std::error_code error;
        if (std::filesystem::is_directory(folder, error)) return {};
        if (std::filesystem::exists(folder, error)) {
          return fmt::format("{}: {} is not a folder", path, folder.string());
        }
        return fmt::format("{}: the folder {} does not exist (create it first)", path,
                           folder.string());
      },
      "PATH in an existing folder", "InExistingFolder");
}

CLI::Option* AddOverwriteOption(CLI::App* command, bool* overwrite) {
  return command->add_flag("--overwrite", *overwrite,
                           "replace an existing output that depth-hints did not make for this "
                           "job (never an input of the run, never through a symbolic link)");
}

cv::Size ParseSize(const std::string& text) {
  int width = 0, height = 0;
  char separator = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &separator, &height, &rest) != 3 ||
      separator != 'x' || width <= 0 || height <= 0) {
    throw CLI::ValidationError(fmt::format("size '{}' is not WIDTHxHEIGHT, e.g. 1024x320", text));
  }
  if (!WithinImageLimits(width, height)) {
    throw CLI::ValidationError(fmt::format(
        "size '{}' is beyond the largest image this tool makes ({} px a side, {} px in all)", text,
        kMaxImageSide, kMaxImagePixels));
  }
  return {width, height};
}

}  // namespace depth_hints::cli
