// sim/campaign/campaign_reader.hpp: pieces of the campaign file's reader that
// other readers share (the calibration file's target metric).
#pragma once
#include <filesystem>
#include <set>
#include <string>

#include "../scene/toml_reader.hpp"
#include "mpsquake/sim/campaign.hpp"

namespace mpsquake::detail {

/// The text of `file` (into `text`) parsed as TOML; a scene_error naming the
/// file (and line) when it cannot be read or parsed. `what` says what was
/// expected ("a campaign file (.toml)").
toml::table read_toml_file(const std::filesystem::path& file, const char* what, std::string& text);

/// One metric table (the keys of a [[metrics]] table) at `path`; its name
/// must not be in `names` (added to it).
campaign_metric read_metric_table(const scene_io::ctx& c, const toml::table& t, const std::string& path,
                                  std::set<std::string>& names);

}  // namespace mpsquake::detail
