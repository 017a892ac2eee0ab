#pragma once
// What the follower understands of a sentence: its lexicon (the six counts and four directions
// of the box step), the likelihood over the pattern's steps that its words give, and how a word
// is misheard. Directions are in the follower's own frame (its forward and left), which it maps
// to the world through its heading. W frame; SI units.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "duet/human/perception.h"

namespace duet::human {

/// A content word: a count (1..6) or a direction along the follower's own forward or left.
struct Word {
  enum class Kind { Count, Direction };
  Kind kind = Kind::Count;
  int count = 0;    ///< 1..6 for a count
  /// A direction: +1 forward / -1 back (axis 0) or +1 left / -1 right (axis 1).
  int axis = 0, sign = 0;
  bool operator==(const Word& o) const { return kind == o.kind && count == o.count && axis == o.axis && sign == o.sign; }
};

/// The follower's lexicon, in one place. Content words: "one".."six" (counts), "forward",
/// "back" / "backward", "left", "right" (directions in its own frame). Any other word ("step",
/// "and") carries nothing. Case and punctuation are ignored. nullopt: not a content word.
std::optional<Word> lookUpWord(const std::string& word);

/// The sentence's words, lower case, letters only (punctuation and digits split and dropped).
std::vector<std::string> splitWords(const std::string& sentence);

/// The other words of `w`'s closed set, any of which a mishearing may put in its place: a
/// count's five other counts, in counting order after it ("five": six, one, two, three, four);
/// a direction's opposite. People mishear within the set they expect
/// (Miller, Heise & Lichten 1951: a small, known vocabulary is heard at an SNR 18 dB worse than
/// a large one, so its confusions fall on its own members).
std::vector<Word> confusionSet(const Word& w);

/// Likelihood of each of `n` pattern steps given a heard count: 1 for step count - 1, and for
/// the others 1 - (1 - error_rate) * familiarity (a count only tells someone who knows which
/// step has that number; familiarity 0: flat).
std::vector<double> calcCountLikelihood(int count, int n, double familiarity, double error_rate);

/// Likelihood of each pattern step given the heard directions: 1 for a step whose displacement,
/// in the follower's frame (forward_W, its forward in W; its left is forward_W turned +90 deg
/// about z), has each named direction (that component's sign, at least kNamedShare of the step
/// length) and no unnamed component (below kNamedShare of the length); error_rate for others.
std::vector<double> calcDescriptionLikelihood(const std::vector<Word>& directions,
                                              const std::vector<PatternStep>& pattern,
                                              const Eigen::Vector2d& forward_W, double error_rate);

/// A component of a step under this share of its length is "not that way" (0.3: the box step's
/// named components are 0.67-1.0 of the length and its unnamed ones 0, so any share in between
/// separates them; 0.3 is the share the hand-spacing channel uses for "along the arms").
constexpr double kNamedShare = 0.3;

}  // namespace duet::human
