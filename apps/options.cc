#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "commands.h"
#include "image/image_io.h"

namespace depth_hints::cli {

int RunCommandLine(CLI::App& app, int argc, char** argv, const int& status) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const std::exception& error) {
    fmt::print(stderr, "depth-hints: error: {}\n", error.what());
    return kExitError;
  }
  return status;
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
