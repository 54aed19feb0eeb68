#include "agility/slew_batch.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <tuple>

#include "errors/input_error.h"

namespace cmgatlas {

namespace {

[[noreturn]] void fail(const std::string& source, size_t line, int column, const std::string& what) {
  throw InputError(source + ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "") + ": " +
                   what);
}

double read_number(const char*& p, const char* end, const std::string& source, size_t line, int column) {
  while (p < end && *p == ' ') ++p;
  double v = 0.0;
  const auto r = std::from_chars(p, end, v);
  if (r.ec != std::errc() || !std::isfinite(v)) fail(source, line, column, "not a finite number");
  p = r.ptr;
  while (p < end && *p == ' ') ++p;
  return v;
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// v with 9 decimals, trailing zeros dropped ("12.5", "-0.000000001", "0"), written at `p` (at most 32 characters):
// integer digits, some 5 times faster than the shortest round-trip form, and finer than any slew time or axis needs
// (1e-9 s, 1e-9 of a unit axis). Returns the end.
char* write_fixed9(char* p, double v) {
  if (!(std::abs(v) < 1e9)) return std::to_chars(p, p + 32, v).ptr;
  long long scaled = std::llround(std::abs(v) * 1e9);
  if (scaled == 0) return *p = '0', p + 1;
  if (v < 0.0) *p++ = '-';
  p = std::to_chars(p, p + 12, scaled / 1000000000LL).ptr;
  long long frac = scaled % 1000000000LL;
  if (frac == 0) return p;
  *p = '.';
  for (int k = 9; k >= 1; --k) p[k] = static_cast<char>('0' + frac % 10), frac /= 10;
  int n = 9;
  while (p[n] == '0') --n;
  return p + n + 1;
}

}  // namespace

void check_slew_pairs_header(std::string_view line, const std::string& source) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line != kSlewPairsHeader) fail(source, 1, 0, "the header must be " + std::string(kSlewPairsHeader));
}

size_t parse_slew_lines(std::string_view text, const std::string& source, size_t first_line, SlewPairs& pairs) {
  const char* p = text.data();
  const char* const end = p + text.size();
  size_t line = first_line;
  for (; p < end; ++line) {
    const char* eol = std::find(p, end, '\n');
    const char* stop = (eol > p && eol[-1] == '\r') ? eol - 1 : eol;
    if (stop != p) {
      for (int c = 0; c < 8; ++c) {
        (c < 4 ? pairs.from : pairs.to).push_back(read_number(p, stop, source, line, c + 1));
        if (c < 7 && (p >= stop || *p++ != ',')) fail(source, line, c + 1, "expected 8 comma-separated numbers");
      }
      if (p != stop) fail(source, line, 8, "expected 8 comma-separated numbers");
      pairs.lines.push_back(line);
    }
    p = eol < end ? eol + 1 : end;
  }
  return line;
}

SlewPairs parse_slew_pairs(std::string_view text, const std::string& source) {
  const size_t eol = std::min(text.find('\n'), text.size());
  check_slew_pairs_header(text.substr(0, eol), source);
  SlewPairs pairs;
  pairs.from.reserve(text.size() / 20), pairs.to.reserve(text.size() / 20), pairs.lines.reserve(text.size() / 80);
  parse_slew_lines(text.substr(std::min(eol + 1, text.size())), source, 2, pairs);
  return pairs;
}

std::string slew_pairs_csv(const SlewPairs& pairs) {
  std::string out(kSlewPairsHeader);
  out += '\n';
  for (size_t i = 0; i < pairs.size(); ++i) {
    for (int c = 0; c < 8; ++c) {
      append_number(out, c < 4 ? pairs.from[4 * i + c] : pairs.to[4 * i + c - 4]);
      out += c < 7 ? ',' : '\n';
    }
  }
  return out;
}

void append_slew_times(std::string& out, const AgilityModel& model, const SlewPairs& pairs, const std::string& source,
                       const DirectSlewFn& direct) {
  // Each line written in place: 6 numbers of at most 32 characters, the separators and a status.
  constexpr size_t kLineMax = 6 * 33 + 2;
  size_t used = out.size();
  for (size_t i = 0; i < pairs.size(); ++i) {
    SlewAnswer a;
    try {
      a = model.slew(Quaternion(&pairs.from[4 * i]), Quaternion(&pairs.to[4 * i]));
    } catch (const InputError& e) {
      const size_t line = i < pairs.lines.size() ? pairs.lines[i] : i + 2;
      throw InputError(source + ":" + std::to_string(line) + ": " + e.what());
    }
    std::string status;
    std::optional<double> T_direct;
    if (direct) std::tie(T_direct, status) = direct(a.axis, a.angle_deg);
    if (out.size() < used + kLineMax + status.size())
      out.resize(std::max(2 * out.size(), used + kLineMax + status.size() + (1u << 16)));
    char* p = out.data() + used;
    for (const double v : {a.T_s, a.axis.x(), a.axis.y(), a.axis.z()}) p = write_fixed9(p, v), *p++ = ',';
    p = write_fixed9(p, a.angle_deg);
    if (direct) {
      *p++ = ',';
      if (T_direct) p = write_fixed9(p, *T_direct);
      *p++ = ',';
      p = std::copy(status.begin(), status.end(), p);
    }
    *p++ = '\n';
    used = static_cast<size_t>(p - out.data());
  }
  out.resize(used);
}

std::string slew_times_csv(const AgilityModel& model, const SlewPairs& pairs, const std::string& source,
                           const DirectSlewFn& direct) {
  std::string out(direct ? kSlewTimesCheckedHeader : kSlewTimesHeader);
  out += '\n';
  append_slew_times(out, model, pairs, source, direct);
  return out;
}

size_t stream_slew_times(const AgilityModel& model, const ReadFn& read, const WriteFn& write, const std::string& source,
                         const DirectSlewFn& direct) {
  constexpr size_t kBlock = 1u << 20;
  std::string text, out;
  SlewPairs pairs;
  bool header = false, end = false;
  size_t line = 2, count = 0;
  while (!end) {
    const size_t kept = text.size();
    text.resize(kept + kBlock);
    const size_t n = read(text.data() + kept, kBlock);
    text.resize(kept + n);
    end = n == 0;
    // The whole lines read so far (all of it at the end), the rest kept for the next block.
    const size_t cut = end ? text.size() : text.rfind('\n') + 1;
    if (cut == 0 && !end) continue;  // no line end yet (rfind gave npos)
    std::string_view whole(text.data(), cut);
    if (!header) {
      const size_t eol = whole.find('\n');
      if (eol == std::string_view::npos && !end) continue;
      check_slew_pairs_header(whole.substr(0, std::min(eol, whole.size())), source);
      whole.remove_prefix(std::min(eol + 1, whole.size()));
      header = true;
      out.assign(direct ? kSlewTimesCheckedHeader : kSlewTimesHeader);
      out += '\n';
    }
    pairs.from.clear(), pairs.to.clear(), pairs.lines.clear();
    line = parse_slew_lines(whole, source, line, pairs);
    append_slew_times(out, model, pairs, source, direct);
    count += pairs.size();
    if (!out.empty()) write(out);
    out.clear();
    text.erase(0, cut);
  }
  return count;
}

}  // namespace cmgatlas
