// CsvTable: a whole CSV file (setpoints.csv, trace.csv) read for checking, columns by name.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace glidepath::cli_testing {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // The column named `name`; a test failure (and header.size()) when there is none.
  std::size_t Column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return header.size();
  }
  long long Integer(std::size_t row, std::size_t column) const { return std::stoll(rows.at(row).at(column)); }
  double Number(std::size_t row, std::size_t column) const { return std::stod(rows.at(row).at(column)); }
};

inline std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

// Reads `path`; every row must have the header's number of fields.
inline CsvTable ReadCsv(const std::filesystem::path& path) {
  CsvTable table;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) {
    ADD_FAILURE() << path << " is empty";
    return table;
  }
  table.header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    table.rows.push_back(SplitCsvLine(line));
    if (table.rows.back().size() != table.header.size()) {
      ADD_FAILURE() << path << " row " << table.rows.size() << " has " << table.rows.back().size() << " fields: " << line;
      break;
    }
  }
  return table;
}

}  // namespace glidepath::cli_testing
