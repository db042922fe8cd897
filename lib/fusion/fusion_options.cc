#include "fusion/fusion_options.h"

namespace depth_hints {

const char* HoleRuleName(HoleRule rule) {
  switch (rule) {
    case HoleRule::kReference:
      return "reference";
    case HoleRule::kNeverWin:
      return "never-win";
    case HoleRule::kConfidence:
      return "confidence";
    case HoleRule::kCrossCheck:
      return "cross-check";
  }
  return "";
}

std::optional<HoleRule> ParseHoleRule(const std::string& name) {
  for (HoleRule rule :
       {HoleRule::kReference, HoleRule::kNeverWin, HoleRule::kConfidence, HoleRule::kCrossCheck}) {
    if (name == HoleRuleName(rule)) return rule;
  }
  return std::nullopt;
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

const char* ConfidenceSignalName(ConfidenceSignal signal) {
  switch (signal) {
    case ConfidenceSignal::kLoss:
      return "loss";
    case ConfidenceSignal::kMargin:
      return "margin";
    case ConfidenceSignal::kIdentityMargin:
      return "identity-margin";
    case ConfidenceSignal::kHoleMargin:
      return "hole-margin";
    case ConfidenceSignal::kAgreement:
      return "agreement";
    case ConfidenceSignal::kCombined:
      return "combined";
    case ConfidenceSignal::kCombinedHole:
      return "combined-hole";
  }
  return "";
}

std::optional<ConfidenceSignal> ParseConfidenceSignal(const std::string& name) {
  for (size_t k = 0; k < kConfidenceSignalCount; ++k) {
    const auto signal = static_cast<ConfidenceSignal>(k);
    if (name == ConfidenceSignalName(signal)) return signal;
  }
  return std::nullopt;
}

}  // namespace depth_hints
