// The confidence 1..255 of a hint pixel from what the sweep says about its winner (its
// signals), and the words that say what a value means. Pure functions: safe from any thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fusion/fusion_options.h"

namespace depth_hints {

// One pixel's ConfidenceSignals.
struct PixelSignals {
  float loss = 0, margin = 0, identity_margin = 0, hole_margin = 0;
  int agreement = 0;
};

// The confidence 1..255 of a pixel with a hint from its signals, for `candidates` candidates:
// a fixed monotone map of one signal (kCombined, kCombinedHole: see confidence.cc), so that a
// higher value means a hint more likely right. ConfidenceScale says the same in words, for the
// store.
uint8_t ConfidenceFromSignals(ConfidenceSignal signal, const PixelSignals& pixel, int candidates);
// One line: what a confidence value of `signal` means.
std::string ConfidenceScale(ConfidenceSignal signal);

// The losses the fusion tracks per pixel of a row (ConfidenceSignals' margins are their
// differences to `loss`), and the agreement counts.
struct RowLosses {
  std::vector<float> loss, other, identity, hole;
  std::vector<uint8_t> agreement;
};
// The fusion's own row pass of the confidence (a float fast path, made exact near rounding
// points): 0 where has_hint is 0, else ConfidenceFromSignals of {loss, other - loss,
// identity - loss, hole - loss, agreement}. All vectors of one length.
std::vector<uint8_t> ConfidenceOfRow(ConfidenceSignal signal, const RowLosses& row,
                                     const std::vector<uint8_t>& has_hint, int candidates);

}  // namespace depth_hints
