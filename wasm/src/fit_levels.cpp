#include "fit_levels.h"

#include "fit_extents.h"

namespace dp {

size_t fit_and_drop(std::vector<DifferentialPoint>& dps, const std::vector<OrientedPoint>& pieces,
                    const std::vector<OrientedPoint>& check, bool drop) {
  const FitReport fit = fit_extents(dps, pieces, check);
  if (!drop) return 0;
  std::vector<DifferentialPoint> kept;
  kept.reserve(dps.size() - fit.unused);
  for (size_t i = 0; i < dps.size(); ++i)
    if (fit.used[i]) kept.push_back(dps[i]);
  dps.swap(kept);
  return fit.unused;
}

std::vector<size_t> fit_levels(std::vector<DpLevel>& levels, const std::vector<OrientedPoint>& pieces,
                               const std::vector<OrientedPoint>& check) {
  std::vector<size_t> dropped;
  for (DpLevel& level : levels) dropped.push_back(fit_and_drop(level.dps, pieces, check, true));
  return dropped;
}

}  // namespace dp
