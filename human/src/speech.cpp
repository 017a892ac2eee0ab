#include "duet/human/speech.h"

#include <array>
#include <cctype>
#include <cmath>
#include <utility>

namespace duet::human {

namespace {

using Kind = Word::Kind;

Word count(int n) { return {Kind::Count, n, 0, 0}; }
Word direction(int axis, int sign) { return {Kind::Direction, 0, axis, sign}; }

}  // namespace

std::optional<Word> lookUpWord(const std::string& word) {
  // The box step's vocabulary (robot/src/footsteps.cpp: its count words and SD phrases).
  static const std::array<std::pair<const char*, Word>, 11> kLexicon{{
      {"one", count(1)},
      {"two", count(2)},
      {"three", count(3)},
      {"four", count(4)},
      {"five", count(5)},
      {"six", count(6)},
      {"forward", direction(0, +1)},
      {"back", direction(0, -1)},
      {"backward", direction(0, -1)},
      {"left", direction(1, +1)},
      {"right", direction(1, -1)},
  }};
  std::string w;
  for (char c : word)
    if (std::isalpha(static_cast<unsigned char>(c))) w += char(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [text, meaning] : kLexicon)
    if (w == text) return meaning;
  return std::nullopt;
}

std::vector<std::string> splitWords(const std::string& sentence) {
  std::vector<std::string> words;
  std::string w;
  for (char c : sentence) {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      w += char(std::tolower(static_cast<unsigned char>(c)));
    } else if (!w.empty()) {
      words.push_back(w);
      w.clear();
    }
  }
  if (!w.empty()) words.push_back(w);
  return words;
}

std::vector<Word> confusionSet(const Word& w) {
  std::vector<Word> set;
  if (w.kind == Kind::Count) {
    for (int k = 1; k < 6; ++k) set.push_back(count((w.count - 1 + k) % 6 + 1));
  } else {
    set.push_back(direction(w.axis, -w.sign));
  }
  return set;
}

std::vector<double> calcCountLikelihood(int count, int n, double familiarity, double error_rate) {
  const double other = 1 - (1 - error_rate) * familiarity;
  std::vector<double> l(std::size_t(n), other);
  const int h = ((count - 1) % n + n) % n;
  l[std::size_t(h)] = 1.0;
  return l;
}

std::vector<double> calcDescriptionLikelihood(const std::vector<Word>& directions,
                                              const std::vector<PatternStep>& pattern,
                                              const Eigen::Vector2d& forward_W, double error_rate) {
  const Eigen::Vector2d fwd = forward_W.normalized();
  const std::array<Eigen::Vector2d, 2> axes{fwd, Eigen::Vector2d(-fwd.y(), fwd.x())};  // forward, left
  std::vector<double> l;
  for (const PatternStep& s : pattern) {
    const double length = s.displacement.norm();
    bool fits = length > 0;
    for (int axis = 0; axis < 2 && fits; ++axis) {
      const double c = s.displacement.dot(axes[std::size_t(axis)]);
      int named = 0;  // the sign the words give this axis; 0: not named; 2: both ways named
      for (const Word& w : directions)
        if (w.kind == Kind::Direction && w.axis == axis) named = named == 0 || named == w.sign ? w.sign : 2;
      if (named == 0) fits = std::abs(c) < kNamedShare * length;
      else fits = named != 2 && named * c >= kNamedShare * length;
    }
    l.push_back(fits ? 1.0 : error_rate);
  }
  return l;
}

}  // namespace duet::human
