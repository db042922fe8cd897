// What stores of one job agree on: their attributes (all but the creation time) as named texts,
// to compare the shards of a run or a resumed run with the one it continues.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "store/hint_store.h"

namespace depth_hints {

// (name, value) in a fixed order; floats with enough digits to tell any two apart.
std::vector<std::pair<std::string, std::string>> AttributeValues(const StoreAttributes& attributes);

// "<name> is '<a>' in <a_label> but '<b>' in <b_label>" for the first attribute that differs (each
// value cut as ShortText cuts it); empty when they all agree.
std::string AttributeDifference(const StoreAttributes& a, const std::string& a_label,
                                const StoreAttributes& b, const std::string& b_label);

}  // namespace depth_hints
