#include "duet/experiments/questionnaire.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace duet::experiments {

int rateItem(double v, const ResponseStyle& style, double noise) {
  const double mu = 1 + 4 * v;
  const double y = 3 + style.scale_use * (mu - 3) + style.acquiescence + noise;
  return int(std::clamp(std::lround(y), 1L, 5L));
}

double feltValue(double v, double noise) { return v + noise / 4; }

Picks pickBestWorst(const std::vector<double>& scores, double delta) {
  Picks p;
  p.best.assign(scores.size(), 0.0);
  p.worst.assign(scores.size(), 0.0);
  const auto [lo, hi] = std::minmax_element(scores.begin(), scores.end());
  const double min = *lo, max = *hi;
  // Nothing stands out when every trial is within the participant's noise (delta) of every
  // other: it names none.
  if (max - min <= delta) {
    p.abstained = true;
    return p;
  }
  // Named best: within delta of the best and standing out from the worst by more than delta
  // (so no trial is named best and worst at once; one within delta of both ends is named in
  // neither list). Each of the n named weighs 1/n.
  auto name = [&](std::vector<double>& w, auto&& stands_out) {
    int n = 0;
    for (std::size_t j = 0; j < scores.size(); ++j) n += stands_out(scores[j]);
    for (std::size_t j = 0; j < scores.size(); ++j)
      if (stands_out(scores[j])) w[j] = 1.0 / n;
  };
  name(p.best, [&](double m) { return m >= max - delta && m > min + delta; });
  name(p.worst, [&](double m) { return m <= min + delta && m < max - delta; });
  return p;
}

std::vector<Picks> answersSoFar(const std::vector<double>& scores, double delta) {
  std::vector<Picks> out;
  for (std::size_t k = 1; k <= scores.size(); ++k)
    out.push_back(pickBestWorst(std::vector<double>(scores.begin(), scores.begin() + long(k)), delta));
  return out;
}

int comfortAfter(int comfort_pre, double mean_comfort, double beta) {
  const double expected = (comfort_pre - 1) / 4.0;
  return int(std::clamp(std::lround(comfort_pre + beta * 4 * (mean_comfort - expected)), 1L, 5L));
}

bool wouldDanceAgain(int comfort_post) { return comfort_post >= 3; }

void drawRatingNoise(const Participant& who, std::vector<TrialRow>& rows, std::uint64_t seed) {
  // A stream per (seed, participant): splitmix64 decorrelates nearby seeds.
  Rng rng(seed * 0xD1B54A32D192ED03ULL + std::uint64_t(who.id) * 0x9E3779B97F4A7C15ULL + 0x7a3e5c0f);
  for (auto& r : rows) {
    r.comfort_noise = who.style.noise_sd * rng.normal();
    r.confidence_noise = who.style.noise_sd * rng.normal();
  }
}

SessionAnswers answerSession(const Participant& who, std::vector<TrialRow>& rows, double beta) {
  const double delta = who.style.indifference();
  double comfort_sum = 0;
  for (auto& r : rows) {
    r.comfort_rating = rateItem(r.comfort, who.style, r.comfort_noise);
    r.confidence_rating = rateItem(r.confidence, who.style, r.confidence_noise);
    r.felt = (feltValue(r.comfort, r.comfort_noise) + feltValue(r.confidence, r.confidence_noise)) / 2;
    comfort_sum += r.comfort;
  }
  SessionAnswers s;
  std::vector<double> block_means;
  std::vector<int> blocks;
  for (int block = 1; block <= kBlocks; ++block) {
    std::vector<TrialRow*> in_block;
    std::vector<double> scores;
    for (auto& r : rows)
      if (r.trial.block == block) in_block.push_back(&r), scores.push_back(r.felt);
    if (in_block.empty()) continue;
    // Asked after every trial; the answer after the block's last one is the one that counts.
    const Picks last = answersSoFar(scores, delta).back();
    for (std::size_t j = 0; j < in_block.size(); ++j) {
      in_block[j]->chosen_best = last.best[j], in_block[j]->chosen_worst = last.worst[j];
      in_block[j]->abstained_best = in_block[j]->abstained_worst = last.abstained;
    }
    double mean = 0;
    for (double m : scores) mean += m;
    block_means.push_back(mean / double(scores.size()));
    blocks.push_back(block);
  }
  if (!block_means.empty()) {
    const Picks b = pickBestWorst(block_means, delta);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      if (b.best[k] > 0) s.best_block.push_back(blocks[k]);
      if (b.worst[k] > 0) s.worst_block.push_back(blocks[k]);
    }
  }
  const double mean_comfort = rows.empty() ? 0 : comfort_sum / double(rows.size());
  s.comfort_post = comfortAfter(who.comfort_pre, mean_comfort, beta);
  s.dance_again = wouldDanceAgain(s.comfort_post);
  return s;
}

namespace {

void meanSd(const std::vector<double>& v, double& mean, double& sd) {
  mean = 0, sd = 0;
  if (v.empty()) return;
  for (double x : v) mean += x;
  mean /= double(v.size());
  if (v.size() < 2) return;
  for (double x : v) sd += (x - mean) * (x - mean);
  sd = std::sqrt(sd / double(v.size() - 1));
}

}  // namespace

std::vector<SignalRow> summariseSignals(const std::vector<TrialRow>& rows, int n_participants) {
  // P per study trial, then per signal the mean over its trials (HW+HD runs twice).
  std::map<int, double> p_trial;
  for (const auto& t : studyTrials()) p_trial[t.id] = 3;
  for (const auto& r : rows) p_trial[r.trial.id] += 2.0 / n_participants * (r.chosen_best - r.chosen_worst);
  std::vector<SignalRow> out;
  for (const auto& t : studyTrials()) {
    if (std::any_of(out.begin(), out.end(), [&](const SignalRow& s) { return s.signals == t.signals; })) continue;
    SignalRow s;
    s.signals = t.signals;
    double p = 0;
    for (const auto& u : studyTrials())
      if (u.signals == t.signals) ++s.trials, p += p_trial[u.id];
    s.P = p / s.trials;
    std::vector<double> c, f;
    for (const auto& r : rows)
      if (r.trial.signals == t.signals) c.push_back(r.comfort), f.push_back(r.confidence);
    s.ratings = int(c.size());
    meanSd(c, s.comfort_mean, s.comfort_sd);
    meanSd(f, s.confidence_mean, s.confidence_sd);
    out.push_back(s);
  }
  return out;
}

}  // namespace duet::experiments
