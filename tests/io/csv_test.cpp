#include <doctest/doctest.h>

#include "errors/input_error.h"
#include "io/csv.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::io;

namespace {

std::string message_of(const std::string& text) {
  return test::input_error_of([&] { parse_csv(text, "t.csv"); });
}

}  // namespace

TEST_CASE("CSV fields with commas, quotes and line breaks round-trip through csv_line and parse_csv") {
  const std::vector<std::string> fields = {"plain", "a,b", "say \"hi\"", "two\nlines", "", "x"};
  const std::string text = csv_line({"c1", "c2", "c3", "c4", "c5", "c6"}) + csv_line(fields) + csv_line(fields);
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  const CsvTable t = parse_csv(text, "t.csv");
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0] == fields);
  CHECK(t.row_lines[0] == 2);
  CHECK(t.row_lines[1] == 4);  // the quoted line break counts
  CHECK(parse_csv("a,b\r\n1,2\r\n", "t.csv").rows[0] == std::vector<std::string>{"1", "2"});
  CHECK(parse_csv("a,b\n1,2", "t.csv").rows.size() == 1);  // no final line break
}

TEST_CASE("Malformed CSV is rejected with file, line and column") {
  CHECK(message_of("") == "t.csv:1:1: empty file: expected a header line");
  CHECK(message_of("a,b\n1,2,3\n") == "t.csv:2:1: row has 3 fields, the header 2");
  CHECK(message_of("a,b\n1,\"2\n") == "t.csv:3:1: unterminated quoted field");
  CHECK(message_of("a,b\n1,x\"y\"\n") == "t.csv:2:4: a quote inside an unquoted field");
  CHECK(message_of("a,b\n1,\"y\"z\n") ==
        "t.csv:2:6: text after a closing quote (quote the whole field, double the quotes inside)");
  CHECK(message_of("a,a\n") == "t.csv:1:2: column \"a\" appears twice in the header");
  CHECK(message_of("a,\n") == "t.csv:1:2: empty column name in the header");
  CHECK(message_of(std::string("a\n1\0", 5)) == "t.csv:2:2: NUL byte: not a text CSV");
}

TEST_CASE("Typed access names the field and never reads an empty or malformed number as 0") {
  const CsvTable t = parse_csv("x,n,s\n1.5,7,ok\n,x,no\nnan,1e400,ok\n", "t.csv");
  const CsvReader in(t);
  CHECK(in.number(0, 0) == 1.5);
  CHECK(in.integer(0, 1, 0, 10) == 7);
  CHECK(in.choice(0, 2, {"ok", "no"}) == "ok");
  CHECK_FALSE(in.optional_number(1, 0).has_value());
  auto msg = [](auto f) { return test::input_error_of(f); };
  CHECK(msg([&] { in.number(1, 0); }) == "t.csv:3:1 (x): empty, expected a number");
  CHECK(msg([&] { in.integer(1, 1, 0, 10); }) == "t.csv:3:2 (n) = \"x\": not an integer");
  CHECK(msg([&] { in.integer(0, 1, 0, 5); }) == "t.csv:2:2 (n) = 7: must be in [0, 5]");
  CHECK(msg([&] { in.number(2, 0); }) == "t.csv:4:1 (x) = \"nan\": not a finite number");
  CHECK(msg([&] { in.number(2, 1); }) == "t.csv:4:2 (n) = \"1e400\": not a finite number");
  CHECK(msg([&] { in.choice(1, 2, {"ok"}); }) == "t.csv:3:3 (s) = \"no\": must be one of ok");
  CHECK(msg([&] { in.column("y"); }) == "t.csv:1: column \"y\" is missing from the header");
}
