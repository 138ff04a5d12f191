// sim/campaign/campaign_reader.hpp: pieces of the campaign file's reader that
// other readers share (the calibration file's target metric).
#pragma once
#include <set>
#include <string>

#include "../scene/toml_reader.hpp"
#include "mpsquake/sim/campaign.hpp"

namespace mpsquake::detail {

/// One metric table (the keys of a [[metrics]] table) at `path`; its name
/// must not be in `names` (added to it).
campaign_metric read_metric_table(const scene_io::ctx& c, const toml::table& t, const std::string& path,
                                  std::set<std::string>& names);

}  // namespace mpsquake::detail
