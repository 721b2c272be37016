#pragma once
// Logging for plugins and core: spdlog to stderr. Plugins use SIMTUNE_LOG_INFO(...) etc.
#include <spdlog/spdlog.h>

#define SIMTUNE_LOG_DEBUG(...) ::spdlog::debug(__VA_ARGS__)
#define SIMTUNE_LOG_INFO(...) ::spdlog::info(__VA_ARGS__)
#define SIMTUNE_LOG_WARN(...) ::spdlog::warn(__VA_ARGS__)
#define SIMTUNE_LOG_ERROR(...) ::spdlog::error(__VA_ARGS__)
