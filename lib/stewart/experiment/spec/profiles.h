// The CSV files of force.profile and reference.profile (doc/model.md "Force
// profiles, initial state, reference trajectories"), read into a run's
// config. Internal to experiment/spec/.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "stewart/experiment/spec/csv_table.h"
#include "stewart/experiment/spec/key_table.h"
#include "stewart/experiment/spec/layers.h"

namespace stewart::spec_detail {

/// The CSV tables read so far, by key and resolved path: each file is read
/// once per experiment.
using ProfileCache = std::map<std::string, std::shared_ptr<const CsvTable>>;

/// Reads the run's profile files (paths relative to `spec_file`) into its
/// config; returns a digest of their contents for the experiment hash (""
/// when there are none). Throws SpecError at the key of an unreadable file
/// or at the line of bad CSV.
std::string LoadProfiles(Resolved& r, const Layer& leaves, const std::string& spec_file,
                         ProfileCache& cache);

}  // namespace stewart::spec_detail
