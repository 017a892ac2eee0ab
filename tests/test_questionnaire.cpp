// The virtual participant's questionnaire (questionnaire.h): the rating model against its
// closed form (a rounded, clamped normal), the best/worst rule on hand-made scores, the block
// question, general comfort before and after, and P on hand-made rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "duet/experiments/protocol.h"
#include "duet/experiments/questionnaire.h"

namespace {

using namespace duet::experiments;

ResponseStyle style(double s, double b, double sigma) {
  ResponseStyle r;
  r.scale_use = s, r.acquiescence = b, r.noise_sd = sigma;
  return r;
}

TEST(Questionnaire, RatingWithoutNoiseIsTheRoundedLatentValue) {
  const ResponseStyle plain = style(1, 0, 0);
  // round(1 + 4 v): 1.4 -> 1, 1.8 -> 2, 3 -> 3, 3.4 -> 3, 3.8 -> 4, 5 -> 5.
  const std::map<double, int> expected = {{0, 1}, {0.1, 1}, {0.2, 2}, {0.5, 3}, {0.6, 3}, {0.7, 4}, {1, 5}};
  for (const auto& [v, y] : expected) EXPECT_EQ(rateItem(v, plain, 0), y) << v;
  // Extreme responding (s = 2): 3 + 2 (3.8 - 3) = 4.6 -> 5; midpoint (s = 0.5): 3 + 0.5 * 2 = 4.
  EXPECT_EQ(rateItem(0.7, style(2, 0, 0), 0), 5);
  EXPECT_EQ(rateItem(1.0, style(0.5, 0, 0), 0), 4);
  // Acquiescence shifts the answer; the scale's ends clamp it.
  EXPECT_EQ(rateItem(0.5, style(1, 1, 0), 0), 4);
  EXPECT_EQ(rateItem(1.0, style(1, 1, 0), 0), 5);
  EXPECT_EQ(rateItem(0.0, style(1, -1, 0), 0), 1);
  EXPECT_EQ(rateItem(0.5, plain, -0.6), 2);  // 2.4
}

/// Phi(x), the standard normal CDF.
double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Questionnaire, NoisyRatingsFollowTheRoundedClampedNormal) {
  // Y = clamp(round(m + e), 1, 5), e ~ N(0, sigma): P(Y = k) = Phi((k + 1/2 - m) / sigma) -
  // Phi((k - 1/2 - m) / sigma), the ends taking the tails.
  const double v = 0.55, s = 1.2, b = 0.2, sigma = 0.7;
  const double m = 3 + s * (1 + 4 * v - 3) + b;  // 3.44
  std::array<double, 6> p{};
  for (int k = 1; k <= 5; ++k)
    p[std::size_t(k)] = (k == 5 ? 1 : normalCdf((k + 0.5 - m) / sigma)) - (k == 1 ? 0 : normalCdf((k - 0.5 - m) / sigma));
  double mean = 0, m2 = 0, m4 = 0;
  for (int k = 1; k <= 5; ++k) mean += k * p[std::size_t(k)];
  for (int k = 1; k <= 5; ++k) {
    m2 += std::pow(k - mean, 2) * p[std::size_t(k)];
    m4 += std::pow(k - mean, 4) * p[std::size_t(k)];
  }
  const int n = 200000;
  Rng rng(11);
  std::array<int, 6> count{};
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const int y = rateItem(v, style(s, b, sigma), sigma * rng.normal());
    ++count[std::size_t(y)], sum += y, sum2 += double(y) * y;
  }
  const double sample_mean = sum / n, sample_var = (sum2 - n * sample_mean * sample_mean) / (n - 1);
  // 4 standard errors: of a mean sqrt(var / n); of a variance sqrt((mu4 - var^2) / n); of a share
  // sqrt(p (1 - p) / n).
  EXPECT_NEAR(sample_mean, mean, 4 * std::sqrt(m2 / n));
  EXPECT_NEAR(sample_var, m2, 4 * std::sqrt((m4 - m2 * m2) / n));
  EXPECT_NEAR(std::sqrt(sample_var), std::sqrt(m2), 4 * std::sqrt((m4 - m2 * m2) / n) / (2 * std::sqrt(m2)));
  for (int k = 1; k <= 5; ++k) {
    const double pk = p[std::size_t(k)];
    EXPECT_NEAR(double(count[std::size_t(k)]) / n, pk, 4 * std::sqrt(pk * (1 - pk) / n) + 1e-12) << k;
  }
}

TEST(Questionnaire, BestAndWorstNameEveryTrialWithinTheParticipantsNoise) {
  // delta 0.1: 0.9 and 0.85 are both best (1/2 each), 0.2 alone worst.
  const Picks p = pickBestWorst({0.5, 0.9, 0.85, 0.2}, 0.1);
  EXPECT_FALSE(p.abstained);
  EXPECT_EQ(p.best, (std::vector<double>{0, 0.5, 0.5, 0}));
  EXPECT_EQ(p.worst, (std::vector<double>{0, 0, 0, 1}));
  // Nothing stands out (spread 0.05 <= delta): no pick, and a block's weights sum to 0.
  const Picks none = pickBestWorst({0.5, 0.55, 0.52}, 0.1);
  EXPECT_TRUE(none.abstained);
  EXPECT_EQ(none.best, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(none.worst, (std::vector<double>{0, 0, 0}));
  // Just within delta: abstained.
  const Picks close = pickBestWorst({0, 0.06, 0.12}, 0.125);
  EXPECT_TRUE(close.abstained);
  // A spread between delta and 2 delta: the ends are named, each alone, and the middle trial,
  // within delta of both ends, in neither list (never best and worst at once).
  const Picks both = pickBestWorst({0, 0.07, 0.14}, 0.125);
  EXPECT_FALSE(both.abstained);
  EXPECT_EQ(both.best, (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(both.worst, (std::vector<double>{1, 0, 0}));
  // Beyond 2 delta the same; a trial within delta of the best only joins the best.
  const Picks ends = pickBestWorst({0, 0.13, 0.26, 0.2}, 0.125);
  EXPECT_EQ(ends.best, (std::vector<double>{0, 0, 0.5, 0.5}));
  EXPECT_EQ(ends.worst, (std::vector<double>{1, 0, 0, 0}));
}

TEST(Questionnaire, ALaterTrialReplacesThePickSoFar) {
  const auto a = answersSoFar({0.5, 0.2, 0.9, 0.85}, 0.1);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(a[0].abstained);  // one trial: nothing to compare
  EXPECT_EQ(a[1].best, (std::vector<double>{1, 0}));
  EXPECT_EQ(a[1].worst, (std::vector<double>{0, 1}));
  EXPECT_EQ(a[2].best, (std::vector<double>{0, 0, 1}));  // 0.9 replaces 0.5
  EXPECT_EQ(a[3].best, (std::vector<double>{0, 0, 0.5, 0.5}));  // 0.85 joins it: within delta
  EXPECT_EQ(a[3].worst, (std::vector<double>{0, 1, 0, 0}));
}

TEST(Questionnaire, NoTieGoesToTheEarlierTrial) {
  // Equal scores share the pick, and the weights follow the scores, not the order.
  const std::vector<double> s = {0.7, 0.3, 0.7, 0.45};
  const Picks p = pickBestWorst(s, 0);
  EXPECT_EQ(p.best, (std::vector<double>{0.5, 0, 0.5, 0}));
  std::vector<double> r(s.rbegin(), s.rend());
  const Picks q = pickBestWorst(r, 0);
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_EQ(q.best[s.size() - 1 - j], p.best[j]);
    EXPECT_EQ(q.worst[s.size() - 1 - j], p.worst[j]);
  }
}

/// One participant's 13 trials in id order with the given latent comfort and confidence per
/// trial, and no rating noise.
std::vector<TrialRow> session(const std::vector<double>& comfort, const std::vector<double>& confidence) {
  std::vector<TrialRow> rows;
  for (const auto& t : studyTrials()) {
    TrialRow r;
    r.participant = 1, r.position = t.id, r.trial = t;
    r.comfort = comfort[std::size_t(t.id - 1)], r.confidence = confidence[std::size_t(t.id - 1)];
    rows.push_back(r);
  }
  return rows;
}

TEST(Questionnaire, BlockQuestionAndGeneralComfortOnAHandMadeSession) {
  Participant who;
  who.id = 1, who.style = style(1, 0, 0.4), who.comfort_pre = 4;  // delta 0.1
  // Block means of (comfort + confidence) / 2: block 1 0.53125, block 2 0.8, block 3 0.75.
  std::vector<double> c(13, 0.5), f(13, 0.5);
  c[8] = c[9] = 0.8, f[8] = f[9] = 0.8;
  for (int k : {10, 11, 12}) c[std::size_t(k)] = 0.7, f[std::size_t(k)] = 0.8;
  c[1] = 1.0;  // trial 2 (HW) stands out in block 1: (1.0 + 0.5) / 2 = 0.75; the mean (7 * 0.5 + 0.75) / 8
  auto rows = session(c, f);
  const SessionAnswers s = answerSession(who, rows, 0.5);
  EXPECT_EQ(s.best_block, (std::vector<int>{2, 3}));  // 0.75 is within 0.1 of 0.8
  EXPECT_EQ(s.worst_block, (std::vector<int>{1}));
  // Block 1: trial 2 best alone; the other seven, all 0.5, worst at 1/7 each.
  for (const auto& r : rows) {
    EXPECT_NEAR(r.felt, (c[std::size_t(r.trial.id - 1)] + f[std::size_t(r.trial.id - 1)]) / 2, 1e-15);
    EXPECT_EQ(r.comfort_rating, rateItem(r.comfort, who.style, 0));
    if (r.trial.block == 1) {
      EXPECT_DOUBLE_EQ(r.chosen_best, r.trial.id == 2 ? 1.0 : 0.0);
      EXPECT_DOUBLE_EQ(r.chosen_worst, r.trial.id == 2 ? 0.0 : 1.0 / 7);
      EXPECT_FALSE(r.abstained_best);
    }
    if (r.trial.block == 2) {
      EXPECT_TRUE(r.abstained_best && r.abstained_worst);  // SC = SD
    }
    if (r.trial.block == 3) {
      EXPECT_TRUE(r.abstained_best);  // 0.75 each
    }
  }
  // General comfort after: pre 4 expects E = 0.75; the session's mean comfort is
  // (7 * 0.5 + 1.0 + 2 * 0.8 + 3 * 0.7) / 13 = 8.2 / 13.
  double mean = 0;
  for (double x : c) mean += x / 13;
  EXPECT_EQ(s.comfort_post, int(std::lround(4 + 0.5 * 4 * (mean - 0.75))));
  EXPECT_EQ(s.comfort_post, 4);  // 4 + 2 (0.631 - 0.75) = 3.76
  EXPECT_TRUE(s.dance_again);
  // Every block the same: the block question is abstained.
  auto flat = session(std::vector<double>(13, 0.6), std::vector<double>(13, 0.6));
  const SessionAnswers a = answerSession(who, flat, 0.5);
  EXPECT_TRUE(a.best_block.empty() && a.worst_block.empty());
}

TEST(Questionnaire, GeneralComfortMovesTowardsTheExperience) {
  // post = clamp(round(pre + beta 4 (v - (pre - 1) / 4)), 1, 5).
  EXPECT_EQ(comfortAfter(4, 0.3, 0.5), 3);   // 4 - 0.9 = 3.1
  EXPECT_EQ(comfortAfter(5, 0.2, 0.5), 3);   // 5 - 1.6 = 3.4
  EXPECT_EQ(comfortAfter(3, 0.0, 0.5), 2);   // 3 - 1 = 2
  EXPECT_EQ(comfortAfter(3, 1.0, 0.5), 4);   // 3 + 1 = 4
  EXPECT_EQ(comfortAfter(5, 0.0, 1.0), 1);   // beta 1: the experience alone, 1 + 4 v
  EXPECT_EQ(comfortAfter(4, 0.0, 0.0), 4);   // beta 0: the expectation kept
  EXPECT_EQ(comfortAfter(5, 1.0, 0.5), 5);   // met expectations stay
  EXPECT_FALSE(wouldDanceAgain(2));
  EXPECT_TRUE(wouldDanceAgain(3));
}

TrialRow pick(int participant, int trial, double best, double worst) {
  TrialRow r;
  r.participant = participant;
  r.trial = studyTrials()[std::size_t(trial - 1)];
  r.chosen_best = best, r.chosen_worst = worst;
  return r;
}

const SignalRow& signal(const std::vector<SignalRow>& s, const std::string& name) {
  return *std::find_if(s.begin(), s.end(), [&](const SignalRow& x) { return x.signals == name; });
}

TEST(Questionnaire, PreferenceWithRepeatedMixedAndAbstainedPicks) {
  // Two participants. 1: trial 5 (HW+HD #1) best, NS worst. 2: trials 6 (HW+HD #2) and 7
  // (HW+TR) best at 1/2 each, abstained on the worst. Block 2: 1 names SD best and SC worst,
  // 2 abstains on both.
  const std::vector<TrialRow> rows = {pick(1, 5, 1, 0), pick(1, 1, 0, 1), pick(2, 6, 0.5, 0), pick(2, 7, 0.5, 0),
                                      pick(1, 10, 1, 0), pick(1, 9, 0, 1)};
  const auto s = summariseSignals(rows, 2);
  // P = 3 + (2 / 2) sum(best - worst) per trial; per signal the mean of its trials.
  EXPECT_DOUBLE_EQ(signal(s, "HW+HD").P, ((3 + 1) + (3 + 0.5)) / 2);
  EXPECT_DOUBLE_EQ(signal(s, "HW+TR").P, 3.5);
  EXPECT_DOUBLE_EQ(signal(s, "NS").P, 2);
  EXPECT_DOUBLE_EQ(signal(s, "SD").P, 4);
  EXPECT_DOUBLE_EQ(signal(s, "SC").P, 2);
  EXPECT_DOUBLE_EQ(signal(s, "TR").P, 3);  // never named
  EXPECT_EQ(signal(s, "HW+HD").trials, 2);
  // Everybody naming one trial alone best gives 5, worst 1: the bounds.
  const auto all_best = summariseSignals({pick(1, 2, 1, 0), pick(2, 2, 1, 0), pick(1, 3, 0, 1), pick(2, 3, 0, 1)}, 2);
  EXPECT_DOUBLE_EQ(signal(all_best, "HW").P, 5);
  EXPECT_DOUBLE_EQ(signal(all_best, "HD").P, 1);
}

TEST(Questionnaire, PreferenceStaysWithinOneAndFive) {
  // 50 participants answering from random scores and deltas: every trial's P in [1, 5], and
  // P's mean over a block's trials is 3 + (2 / n_p) (named best - named worst) / trials = 3
  // when nobody abstains on one side only (here abstention is on both sides at once).
  Rng rng(5);
  std::vector<TrialRow> rows;
  const int n = 50;
  for (int who = 1; who <= n; ++who)
    for (int block = 1; block <= kBlocks; ++block) {
      std::vector<int> ids;
      std::vector<double> scores;
      for (const auto& t : studyTrials())
        if (t.block == block) ids.push_back(t.id), scores.push_back(rng.uniform());
      const Picks p = pickBestWorst(scores, 0.3 * rng.uniform());
      for (std::size_t j = 0; j < ids.size(); ++j) rows.push_back(pick(who, ids[j], p.best[j], p.worst[j]));
    }
  double sum = 0;
  for (const auto& s : summariseSignals(rows, n)) {
    EXPECT_GE(s.P, 1);
    EXPECT_LE(s.P, 5);
    sum += s.P * s.trials;
  }
  EXPECT_NEAR(sum / 13, 3, 1e-12);
}

TEST(Questionnaire, RatingNoiseIsEachParticipantsOwnStream) {
  ResponseModelParams rm;
  rm.noise_sd = 0.5;
  auto ps = sampleParticipants(400, 9, rm);
  double sum2 = 0;
  int count = 0;
  for (const auto& who : ps) {
    auto rows = session(std::vector<double>(13, 0.5), std::vector<double>(13, 0.5));
    drawRatingNoise(who, rows, 9);
    auto again = rows;
    drawRatingNoise(who, again, 9);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      EXPECT_EQ(rows[k].comfort_noise, again[k].comfort_noise);
      sum2 += rows[k].comfort_noise * rows[k].comfort_noise + rows[k].confidence_noise * rows[k].confidence_noise;
      count += 2;
    }
  }
  // SD of the noise: 0.5 within 4 standard errors (sigma / sqrt(2 n)).
  EXPECT_NEAR(std::sqrt(sum2 / count), 0.5, 4 * 0.5 / std::sqrt(2.0 * count));
}

}  // namespace
