#include "fusion/fusion_options.h"

namespace depth_hints {

template <>
const Registry<HoleRule>& RegistryOf<HoleRule>() {
  static const Registry<HoleRule> registry = MakeRegistry<HoleRule>([](HoleRule rule) {
    switch (rule) {
      case HoleRule::kReference:
        return NamedValue<HoleRule>{rule, "reference", "no hint (as the reference)"};
      case HoleRule::kNeverWin:
        return NamedValue<HoleRule>{rule, "never-win", "the best candidate with a disparity"};
      case HoleRule::kConfidence:
        return NamedValue<HoleRule>{rule, "confidence",
                                    "as never-win, then no hint below --min-confidence"};
      case HoleRule::kCrossCheck:
        return NamedValue<HoleRule>{
            rule, "cross-check",
            "never-win's hints, a failing one replaced by the best candidate that agrees with the "
            "other view, kept where the cross-check confidence is at least --min-confidence"};
    }
    return NamedValue<HoleRule>{};
  });
  return registry;
}

bool HolesCompete(HoleRule rule) {
  switch (rule) {
    case HoleRule::kReference:
      return true;
    case HoleRule::kNeverWin:
    case HoleRule::kConfidence:
    case HoleRule::kCrossCheck:
      return false;
  }
  return false;
}

bool NeedsConfidence(HoleRule rule) {
  switch (rule) {
    case HoleRule::kReference:
    case HoleRule::kNeverWin:
      return false;
    case HoleRule::kConfidence:
    case HoleRule::kCrossCheck:
      return true;
  }
  return false;
}

HolePolicy RecordedHolePolicy(const HolePolicy& policy) {
  return {policy.rule, NeedsConfidence(policy.rule) ? policy.min_confidence : 0};
}

template <>
const Registry<ConfidenceSignal>& RegistryOf<ConfidenceSignal>() {
  using Entry = NamedValue<ConfidenceSignal>;
  static const Registry<ConfidenceSignal> registry =
      MakeRegistry<ConfidenceSignal>([](ConfidenceSignal signal) {
        switch (signal) {
          case ConfidenceSignal::kLoss:
            return Entry{signal, "loss", "the winner's loss"};
          case ConfidenceSignal::kMargin:
            return Entry{signal, "margin", "the best loss of another disparity minus the winner's"};
          case ConfidenceSignal::kIdentityMargin:
            return Entry{signal, "identity-margin",
                         "the unwarped other image's loss minus the winner's"};
          case ConfidenceSignal::kHoleMargin:
            return Entry{signal, "hole-margin", "the best hole's loss minus the winner's"};
          case ConfidenceSignal::kAgreement:
            return Entry{signal, "agreement", "SGBM runs within 1 px of the winner"};
          case ConfidenceSignal::kCombined:
            return Entry{signal, "combined", "agreement, then the loss within it"};
          case ConfidenceSignal::kCombinedHole:
            return Entry{signal, "combined-hole", "combined, raised where a hole loses"};
        }
        return Entry{};
      });
  return registry;
}

}  // namespace depth_hints
