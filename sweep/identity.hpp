#pragma once
// A configuration's identity in a sweep (docs/SWEEP.md "Digests"): the keys whose values differ
// from their reference values. The config_digest of a point (its results-table row, its entry
// in sweep.json) and the design digest hash it, so they name what a configuration sets and stay
// the same when a key is added with a default that keeps the old behaviour.
#include <string>
#include <vector>

#include "sim/config.hpp"

namespace gs::sweep {

// "key = value\n" for every key of the parameter table whose value differs from the key's
// reference value, in key order ("" for the defaults). Values in a form of their own, so that
// the text does not follow how run.toml happens to write numbers: integers in decimal, reals as
// the shortest text that reads back (".0" appended to an integral one), strings in double quotes
// with \" \\ and \uXXXX escapes, true and false.
std::string identity_text(const Config& c);

// XXH3-128 of identity_text, 32 hex digits: the point's config_digest.
std::string config_digest(const Config& c);

// The keys of the parameter table that have no reference value of their own: theirs is their
// current default. A key added to the table gets one (its default) so that a later change of the
// default is seen (tests/test_sweep_design.cpp lists the keys without one).
std::vector<std::string> keys_without_reference();

}  // namespace gs::sweep
