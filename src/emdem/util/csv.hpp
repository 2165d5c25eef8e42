// The small pieces every CSV reader here shares: fields of a line and checked numbers.
#pragma once
#include <string>
#include <vector>

namespace emdem {

// Fields of one line split at `sep`, each trimmed of spaces, tabs and a trailing CR.
std::vector<std::string> split_fields(const std::string& line, char sep = ',');
// The whole field as a number, or Error(where, "'x' is not a number").
double parse_number(const std::string& field, const std::string& where);

}  // namespace emdem
