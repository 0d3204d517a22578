// SPDX-License-Identifier: BSD-3-Clause
#include "stage.hpp"

#include <mutex>
#include <utility>

namespace kfb::cli {
namespace {

std::mutex& stageMutex() {
  static std::mutex mutex;
  return mutex;
}
std::string& stageName() {
  static std::string name = "starting";
  return name;
}

}  // namespace

Stage::Stage(std::string name) {
  std::lock_guard<std::mutex> lock(stageMutex());
  previous_ = std::exchange(stageName(), std::move(name));
}

Stage::~Stage() {
  std::lock_guard<std::mutex> lock(stageMutex());
  stageName() = std::move(previous_);
}

void Stage::rename(std::string name) {
  std::lock_guard<std::mutex> lock(stageMutex());
  stageName() = std::move(name);
}

std::string Stage::current() {
  std::lock_guard<std::mutex> lock(stageMutex());
  return stageName();
}

}  // namespace kfb::cli
