#include "arcik/ik/params.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "ik/number_text.hpp"

namespace arcik {

std::string detail::compactExponent(std::string s) {
  for (const char* from : {"e+0", "e+", "e-0"}) {
    const std::size_t at = s.find(from);
    if (at != std::string::npos) {
      s.replace(at, std::strlen(from), std::strcmp(from, "e-0") == 0 ? "e-" : "e");
      break;
    }
  }
  return s;
}

namespace {

// The shortest text that reads back as x: 0.7298, 1e-13, 1e10; whole numbers below 1e7 in digits.
std::string numberText(double x) {
  char buf[40];
  if (x == std::floor(x) && std::abs(x) < 1e7) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return detail::compactExponent(buf);
}

std::string lowerText(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool unboundedBelow(const ParamRange& r, bool integer) {
  return std::isinf(r.min) || (integer && r.min <= static_cast<double>(std::numeric_limits<int>::min()));
}
bool unboundedAbove(const ParamRange& r, bool integer) {
  return std::isinf(r.max) || (integer && r.max >= static_cast<double>(std::numeric_limits<int>::max()));
}

std::string intervalText(const ParamRange& r, bool integer) {
  const bool lo = !unboundedBelow(r, integer), hi = !unboundedAbove(r, integer);
  std::string s;
  if (lo && hi)
    s = std::string(r.min_open ? "(" : "[") + numberText(r.min) + ", " + numberText(r.max) + (r.max_open ? ")" : "]");
  else if (lo)
    s = std::string(r.min_open ? "> " : ">= ") + numberText(r.min);
  else if (hi)
    s = std::string(r.max_open ? "< " : "<= ") + numberText(r.max);
  else
    s = "any";
  return s;
}

// "0 or [2, 1000000]", "integer >= 1", "0 or integer in [2, 1000000]".
std::string rangeWords(const ParamRange& r, bool integer) {
  std::string interval = intervalText(r, integer);
  const bool bounded = interval[0] == '[' || interval[0] == '(';
  if (integer) interval = interval == "any" ? "integer" : std::string("integer ") + (bounded ? "in " : "") + interval;
  return r.zero ? "0 or " + interval : interval;
}

// A whole decimal number: optional sign and digits only.
bool readInteger(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const char* first = s.data() + (s[0] == '+' ? 1 : 0);
  const auto res = std::from_chars(first, s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

bool readNumber(const std::string& s, double& out) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

}  // namespace

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::Bool: return "bool";
    case ParamType::Enum: return "enum";
  }
  return "?";
}

bool ParamRange::contains(double x) const {
  if (std::isnan(x)) return false;
  if (zero && x == 0.0) return true;
  if (min_open ? !(x > min) : !(x >= min)) return false;
  return max_open ? x < max : x <= max;
}

std::string ParamRange::text() const { return rangeWords(*this, false); }

std::string ParamValue::text() const {
  if (const auto* b = std::get_if<bool>(&v_)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<long long>(&v_)) return std::to_string(*i);
  if (const auto* x = std::get_if<double>(&v_)) return numberText(*x);
  return std::get<std::string>(v_);
}

std::string ParamInfo::rangeText() const {
  std::string s;
  switch (type) {
    case ParamType::Int: s = rangeWords(range, true); break;
    case ParamType::Double: s = rangeWords(range, false); break;
    case ParamType::Bool: s = "true | false"; break;
    case ParamType::Enum:
      for (const auto& v : values) s += (s.empty() ? "" : " | ") + v;
      break;
  }
  for (const auto& r : rules) s += ", " + r;
  return s;
}

std::string ParamInfo::check(const ParamValue& value, ParamValue* out) const {
  const auto& v = value.value();
  // Built only for a message: validate() runs on every solver construction.
  auto got = [&value] { return " (got " + value.text() + ")"; };
  const bool is_text = std::holds_alternative<std::string>(v);
  switch (type) {
    case ParamType::Int: {
      long long x = 0;
      if (const auto* i = std::get_if<long long>(&v)) x = *i;
      else if (!is_text || !readInteger(std::get<std::string>(v), x))
        return "expected an integer" + got();
      if (!range.contains(static_cast<double>(x))) {
        ParamRange interval = range;
        interval.zero = false;
        return std::string("must be ") + (range.zero ? "0 or " : "") + "an " + rangeWords(interval, true) + got();
      }
      if (out) *out = ParamValue(x);
      return "";
    }
    case ParamType::Double: {
      double x = 0.0;
      if (const auto* d = std::get_if<double>(&v)) x = *d;
      else if (const auto* i = std::get_if<long long>(&v)) x = static_cast<double>(*i);
      else if (!is_text || !readNumber(std::get<std::string>(v), x))
        return "expected a number" + got();
      if (!std::isfinite(x)) return "must be a finite number" + got();
      if (!range.contains(x)) {
        const std::string words = rangeWords(range, false);
        return std::string("must be ") + (words[0] == '[' || words[0] == '(' ? "in " : "") + words + got();
      }
      if (out) *out = ParamValue(x);
      return "";
    }
    case ParamType::Bool: {
      bool b = false;
      if (const auto* p = std::get_if<bool>(&v)) b = *p;
      else if (is_text && lowerText(std::get<std::string>(v)) == "true") b = true;
      else if (is_text && lowerText(std::get<std::string>(v)) == "false") b = false;
      else return "expected true or false" + got();
      if (out) *out = ParamValue(b);
      return "";
    }
    case ParamType::Enum: {
      long long index = -1;
      if (is_text)
        for (std::size_t k = 0; k < values.size(); ++k)
          if (lowerText(std::get<std::string>(v)) == values[k]) index = static_cast<long long>(k);
      if (index < 0 || index >= static_cast<long long>(values.size()))
        return "must be one of " + joinedNames(values) + got() +
               (is_text ? didYouMeanHint(std::get<std::string>(v), values) : "");
      if (out) *out = ParamValue(index);
      return "";
    }
  }
  return "unknown type";
}

std::string didYouMeanHint(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 64) return "";
  // A nested parameter written without its prefix: "inertia" for "pso.inertia".
  for (const auto& c : candidates)
    if (c.size() > word.size() + 1 && c.compare(c.size() - word.size() - 1, std::string::npos, "." + word) == 0)
      return "; did you mean '" + c + "'?";
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  const std::size_t limit = std::min<std::size_t>(2, std::max<std::size_t>(1, word.size() / 2));
  return (!best.empty() && best_d <= limit) ? "; did you mean '" + best + "'?" : "";
}

std::string joinedNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace arcik
