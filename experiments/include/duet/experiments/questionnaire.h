#pragma once
// The virtual participant's answers to the study's questionnaire (method.md §6), from what its
// follower felt in each trial: the two ratings (an ordered-probit response model with the
// participant's response style), the best and worst trials of the block so far, the best and
// worst block, general comfort after the session and "would you dance again", and P.
// docs/protocol.md gives the model, its sources and the sizes duet chose.

#include <cstdint>
#include <vector>

#include "duet/experiments/protocol.h"

namespace duet::experiments {

/// A 1..5 answer for a latent value v in [0, 1] (mu = 1 + 4 v on the scale):
/// Y = clamp(round(3 + s (mu - 3) + b + noise), 1, 5), s and b the participant's scale use and
/// acquiescence, noise (scale points) this rating's draw.
int rateItem(double v, const ResponseStyle& style, double noise);

/// The value as felt and remembered, in [0, 1] units: v + noise / 4 (the rating's own noise,
/// a scale point being a quarter of [0, 1]; not clamped: the scale's ends bound the answer, not
/// the feeling).
double feltValue(double v, double noise);

/// "Which felt the best and the worst?": weights per item (1/n for each of the n named, else 0).
struct Picks {
  std::vector<double> best, worst;
  bool abstained = false;  ///< nothing stood out: no item named best nor worst
};
/// best = {j : score_j >= max - delta}, worst = {j : score_j <= min + delta}; abstains when
/// max - min < delta. Ties within delta are all named; neither position nor index breaks them.
/// A trial within delta of both ends (possible when delta <= max - min <= 2 delta) is named in
/// both. @pre scores non-empty, delta >= 0.
Picks pickBestWorst(const std::vector<double>& scores, double delta);
/// The answer after each item in turn (the block so far: answers[k] over items 0..k).
std::vector<Picks> answersSoFar(const std::vector<double>& scores, double delta);

/// Expectation-disconfirmation (Oliver 1980): clamp(round(pre + beta 4 (mean_comfort - E)), 1, 5),
/// E = (pre - 1) / 4 the comfort the participant expected on [0, 1], mean_comfort the session's
/// mean latent comfort.
int comfortAfter(int comfort_pre, double mean_comfort, double beta);
/// "Would you dance again with a robot?": yes iff the general comfort after is at least neutral (3).
bool wouldDanceAgain(int comfort_post);

/// Draws each rating's noise (comfort, then confidence, trial by trial in the participant's
/// order) from the participant's own stream of `seed`, so one participant's draws do not depend
/// on the others'. rows: the participant's trials in order.
void drawRatingNoise(const Participant& who, std::vector<TrialRow>& rows, std::uint64_t seed);

/// Fills the ratings, felt scores and best/worst answers of rows (one participant's trials in
/// its order, comfort, confidence and noise set) and returns its answers after the session.
SessionAnswers answerSession(const Participant& who, std::vector<TrialRow>& rows, double beta);

/// P = 3 + (2 / n_p) sum over participants of (best weight - worst weight) per study trial,
/// and per signal the mean of its trials' P and the mean and SD (n - 1) of the latent proxies.
std::vector<SignalRow> summariseSignals(const std::vector<TrialRow>& rows, int n_participants);

}  // namespace duet::experiments
