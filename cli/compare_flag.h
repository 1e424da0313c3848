// `--compare FLAG=V1,V2,...`: the same command line once per value of one of its flags. Each
// panel's command line is the original one with every --compare and every earlier use of FLAG
// taken out and `--FLAG VALUE` put in (a switch: `--FLAG` for on, nothing for off), and it is
// parsed by the command's own parser, so a value is checked exactly as the flag itself checks it
// and any flag the command learns is comparable without code here.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace baryon::cli {

// The arguments one flag (or a positional argument, flag "") took: argv[first, first + count).
struct ArgSpan {
    std::string flag;
    std::size_t first = 0;
    std::size_t count = 0;
};

// Parses a whole command line as the command does (throwing UsageError on bad usage) and
// returns the spans its arguments took, in order.
using SpanParser = std::function<std::vector<ArgSpan>(const std::vector<std::string>&)>;

struct PanelArgs {
    std::vector<std::string> argv;  // the panel's own command line
    std::string flag;               // "--shading"
    std::string value;              // "flat", or "on" / "off" for a switch
};

// An option as a command's help text lists it: "--size WxH" takes a value, "--wireframe" is a
// switch (the help writes no value after it).
struct HelpOption {
    std::string name;  // "--size", "-o"
    bool takes_value = false;
};

// The options a command's help text lists ("  -o, --output FILE", "  --near N, --far F"), in
// order, each once.
std::vector<HelpOption> options_in_help(const std::string& help);
// Their names alone.
std::vector<std::string> flags_in_help(const std::string& help);

// Expands `spec` ("FLAG=V1,V2,...", FLAG with or without its leading "--") of the command line
// `argv` (whose spans `parse` gives) into one command line per value. Values are separated by
// commas; a flag whose value holds commas itself (X,Y,Z) takes as many as its parser accepts,
// so `background=0,0,0,1,1,1` is two values. `comparable` lists the flags that may be compared;
// `remove` the flags (like --compare itself) no panel keeps. Throws UsageError naming the
// allowed flags for an unknown FLAG, and the flag's own message for a bad value; at most
// `max_panels` values.
std::vector<PanelArgs> expand_compare(const std::vector<std::string>& argv, const std::string& spec,
                                      const std::vector<std::string>& comparable,
                                      const std::vector<std::string>& remove,
                                      const SpanParser& parse, std::size_t max_panels = 16);

}  // namespace baryon::cli
