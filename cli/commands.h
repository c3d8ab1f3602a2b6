#pragma once
#include <string>
#include <vector>

namespace sqe::cli {
int deform_command(const std::vector<std::string>& args);
int demo_command(const std::vector<std::string>& args);
int check_command(const std::vector<std::string>& args);
int render_command(const std::vector<std::string>& args);
int parametrize_command(const std::vector<std::string>& args);
}  // namespace sqe::cli
