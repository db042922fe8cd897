// Every closed set has one registry (util/closed_set.h) from which the command line takes its
// choices and help: each value round-trips through its name, and each name and description is
// in the help of every option that takes the set. (A value missing from a set's description
// switch, or from any other switch on it, is a -Wswitch error of the build.)
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "cli_support.h"
#include "dataset/kitti_layout.h"
#include "dataset/stereo_manifest.h"
#include "fusion/fusion_options.h"
#include "stereo/sgbm_sweep.h"
#include "store/hint_export.h"
#include "store/store_codec.h"

namespace depth_hints {
namespace {

template <typename Enum>
void ExpectWholeRegistry(const char* set) {
  SCOPED_TRACE(set);
  const Registry<Enum>& registry = RegistryOf<Enum>();
  ASSERT_GE(registry.size(), 2u);
  std::set<std::string> names;
  for (size_t k = 0; k < registry.size(); ++k) {
    const NamedValue<Enum>& entry = registry[k];
    EXPECT_EQ(static_cast<size_t>(entry.value), k) << entry.name << ": values are 0, 1, 2, ...";
    EXPECT_TRUE(names.insert(entry.name).second) << entry.name << " is named twice";
    EXPECT_NE(std::string(entry.description), "") << entry.name;
    EXPECT_EQ(ValueNamed<Enum>(NameOf(entry.value)), entry.value) << entry.name;
  }
  EXPECT_FALSE(ValueNamed<Enum>("no-such-name"));
  EXPECT_THROW(RequireValueNamed<Enum>("no-such-name", set), std::invalid_argument);
}

TEST(ClosedSets, EveryValueRoundTripsThroughItsName) {
  ExpectWholeRegistry<HoleRule>("hole rules");
  ExpectWholeRegistry<ConfidenceSignal>("confidence signals");
  EXPECT_EQ(RegistryOf<ConfidenceSignal>().size(), kConfidenceSignalCount);
  ExpectWholeRegistry<MatcherKind>("matchers");
  ExpectWholeRegistry<StoreCodec>("codecs");
  ExpectWholeRegistry<ExportFormat>("export formats");
  ExpectWholeRegistry<StereoLayout>("layouts");
  ExpectWholeRegistry<ImageExtension>("image extensions");
}

// The help of `command` lists every value of Enum with its description after `flag`.
template <typename Enum>
void ExpectHelpLists(const std::string& command, const std::string& flag) {
  SCOPED_TRACE(command + " " + flag);
  std::string help;
  ASSERT_EQ(testing::RunDepthHints(command + " --help", &help), 0) << help;
  // CLI11 wraps long help lines: compare with the whitespace runs made single spaces.
  std::string flat;
  for (char c : help) {
    const bool space = c == ' ' || c == '\n';
    if (!(space && !flat.empty() && flat.back() == ' ')) flat += space ? ' ' : c;
  }
  const size_t option = flat.find(flag + " ");
  ASSERT_NE(option, std::string::npos) << help;
  for (const NamedValue<Enum>& entry : RegistryOf<Enum>()) {
    EXPECT_NE(flat.find(std::string(entry.name) + " " + entry.description, option),
              std::string::npos)
        << entry.name << " is not in the help of " << flag << ":\n"
        << help;
  }
}

TEST(ClosedSets, TheHelpListsEveryValueOfEverySet) {
  ExpectHelpLists<HoleRule>("generate", "--holes");
  ExpectHelpLists<ConfidenceSignal>("generate", "--confidence-signal");
  ExpectHelpLists<MatcherKind>("generate", "--matcher");
  ExpectHelpLists<StoreCodec>("generate", "--codec");
  ExpectHelpLists<StereoLayout>("generate", "Layouts");
  ExpectHelpLists<MatcherKind>("bench", "--matcher");
  ExpectHelpLists<StoreCodec>("merge", "--codec");
  ExpectHelpLists<ExportFormat>("export", "--format");
  ExpectHelpLists<ImageExtension>("generate", "--image-ext");
  ExpectHelpLists<ImageExtension>("split", "--image-ext");
}

}  // namespace
}  // namespace depth_hints
