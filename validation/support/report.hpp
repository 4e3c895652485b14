// A validation's result table: one row per check, printed aligned on stdout
// and optionally written as Markdown, and the exit status that ctest reads.
#pragma once

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace polydem::validation {

class Report {
 public:
  explicit Report(std::string title, std::vector<std::string> columns)
      : title_(std::move(title)), columns_(std::move(columns)) {}

  /// Adds a row; the last cell should say "pass" or "FAIL".
  void row(std::vector<std::string> cells, bool pass) {
    cells.push_back(pass ? "pass" : "FAIL");
    rows_.push_back(std::move(cells));
    all_pass_ = all_pass_ && pass;
  }
  bool all_pass() const { return all_pass_; }

  void print() const {
    std::vector<std::size_t> w(columns_.size() + 1, 0);
    for (std::size_t c = 0; c < columns_.size(); ++c) w[c] = columns_[c].size();
    w.back() = 6;
    for (const auto& r : rows_)
      for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
    std::printf("\n%s\n", title_.c_str());
    auto line = [&](const std::vector<std::string>& cells) {
      for (std::size_t c = 0; c < cells.size(); ++c)
        std::printf("%-*s%s", static_cast<int>(w[c]), cells[c].c_str(), c + 1 < cells.size() ? "  " : "\n");
    };
    std::vector<std::string> head = columns_;
    head.push_back("result");
    line(head);
    for (const auto& r : rows_) line(r);
  }

  void write_markdown(const std::string& path) const {
    // A '|' inside a cell ("|de|/e") is escaped, or it would split the cell.
    auto cell = [](const std::string& c) {
      std::string out;
      for (const char ch : c) {
        if (ch == '|') out += '\\';
        out += ch;
      }
      return out;
    };
    std::ofstream f(path);
    f << "## " << title_ << "\n\n|";
    for (const auto& c : columns_) f << ' ' << cell(c) << " |";
    f << " result |\n|";
    for (std::size_t c = 0; c <= columns_.size(); ++c) f << "---|";
    f << "\n";
    for (const auto& r : rows_) {
      f << "|";
      for (const auto& c : r) f << ' ' << cell(c) << " |";
      f << "\n";
    }
    for (const auto& n : notes_) f << "\n" << n << "\n";
    for (const auto& [png, caption] : figures_) f << "\n![" << caption << "](" << png << ")\n\n*" << caption << "*\n";
  }

  /// A paragraph under the table (Markdown only).
  void note(std::string text) { notes_.push_back(std::move(text)); }
  /// A figure under the table (Markdown only); png relative to the report.
  void figure(std::string png, std::string caption) {
    if (!png.empty()) figures_.emplace_back(std::move(png), std::move(caption));
  }

 private:
  std::vector<std::string> notes_;
  std::vector<std::pair<std::string, std::string>> figures_;
  std::string title_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
  bool all_pass_ = true;
};

inline std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

}  // namespace polydem::validation
