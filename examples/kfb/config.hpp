// SPDX-License-Identifier: BSD-3-Clause
// The kfb CLI's JSON configuration: strict parsing (unknown keys, wrong types and out-of-range
// values are errors naming the key) onto the library's parameter structs.
#ifndef KFB_CLI_CONFIG_HPP_
#define KFB_CLI_CONFIG_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include "kfb/fem/gst-parameters.hpp"

namespace kfb::cli {

/// Everything a config file can set. Every key is optional and defaults to gst-model.md.
struct Config {
  GstParametersTpl<double> gst;
};

/// \brief Parses config text. \param[in] source name used in messages (file path or "<string>")
/// \throws kfb::InvalidArgument naming the key (or the JSON syntax error's position).
Config parseConfig(const std::string& text, const std::string& source);
/// \brief Reads and parses a config file. \throws kfb::FileError, kfb::InvalidArgument
Config loadConfig(const std::string& path);
/// \brief The full config as JSON (what `kfb config` prints for the defaults).
nlohmann::json toJson(const Config& config);

}  // namespace kfb::cli

#endif  // KFB_CLI_CONFIG_HPP_
