#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenegraph/walk.h"

using baryon::scene::Next;
using baryon::scene::Shared;
using baryon::scene::walk;
using baryon::scene::WalkCycle;

namespace {

using Id = std::uint32_t;
using Graph = std::vector<std::vector<Id>>;  // children per node

std::string text(std::span<const Id> path) {
    std::string out;
    for (const Id id : path) {
        if (!out.empty()) out += '/';
        out += std::to_string(id);
    }
    return out;
}

// "+3": a kind of call and a node. Appended, not "+" + string: GCC 12 warns falsely
// (-Wrestrict) about that.
std::string event(char kind, Id id) {
    std::string out(1, kind);
    out += std::to_string(id);
    return out;
}

// Writes every call as "+n" (enter), "-n" (leave), "=n" (again), "!path" (cycle).
struct Recorder {
    const Graph& graph;
    std::vector<std::string> events;
    bool refuse_cycles = true;

    const std::vector<Id>& children(Id id) const { return graph[id]; }
    void enter(std::span<const Id> path) { events.push_back(event('+', path.back())); }
    void leave(std::span<const Id> path) { events.push_back(event('-', path.back())); }
    void again(std::span<const Id> path) { events.push_back(event('=', path.back())); }
    void cycle(const WalkCycle<Id>& c) {
        events.push_back("!" + text(c.path));
        if (refuse_cycles) throw std::runtime_error("cycle " + text(c.loop()));
    }
};

std::vector<std::string> events(const Graph& g, std::vector<Id> roots, Shared shared) {
    Recorder r{g, {}};
    walk(shared, roots, r);
    return r.events;
}

// The walks this one replaced, written recursively: the reference for small graphs.
void reference(const Graph& g, Id id, Shared shared, std::vector<std::uint8_t>& seen,
               std::vector<std::string>& out) {
    if (seen[id]) {
        out.push_back(event('=', id));
        return;
    }
    if (shared == Shared::once) seen[id] = 1;
    out.push_back(event('+', id));
    for (const Id child : g[id]) reference(g, child, shared, seen, out);
    out.push_back(event('-', id));
}

// A random graph without cycles (children only of higher numbers), with shared children.
Graph random_dag(std::mt19937& rng, Id nodes) {
    Graph g(nodes);
    for (Id id = 0; id + 1 < nodes; ++id) {
        const Id count = std::uniform_int_distribution<Id>(0, 3)(rng);
        for (Id k = 0; k < count; ++k)
            g[id].push_back(std::uniform_int_distribution<Id>(id + 1, nodes - 1)(rng));
    }
    return g;
}

}  // namespace

TEST_CASE("the walk enters a node before its children and leaves it after them, in order") {
    const Graph g = {{1, 2}, {3}, {}, {}};
    CHECK(events(g, {0}, Shared::per_path) ==
          std::vector<std::string>{"+0", "+1", "+3", "-3", "-1", "+2", "-2", "-0"});
}

TEST_CASE("a shared child is entered once per path, or once in all with Shared::once") {
    const Graph g = {{1, 2}, {3}, {3}, {4}, {}};
    CHECK(events(g, {0}, Shared::per_path) == std::vector<std::string>{"+0", "+1", "+3", "+4", "-4",
                                                                       "-3", "-1", "+2", "+3", "+4",
                                                                       "-4", "-3", "-2", "-0"});
    CHECK(events(g, {0}, Shared::once) == std::vector<std::string>{"+0", "+1", "+3", "+4", "-4",
                                                                   "-3", "-1", "+2", "=3", "-2",
                                                                   "-0"});
}

TEST_CASE("roots are walked in turn, a root met again is reached again only with Shared::once") {
    const Graph g = {{1}, {}};
    CHECK(events(g, {0, 1, 0}, Shared::per_path) ==
          std::vector<std::string>{"+0", "+1", "-1", "-0", "+1", "-1", "+0", "+1", "-1", "-0"});
    CHECK(events(g, {0, 1, 0}, Shared::once) ==
          std::vector<std::string>{"+0", "+1", "-1", "-0", "=1", "=0"});
}

TEST_CASE("on seeded random graphs the walk visits as the recursive walk does") {
    std::mt19937 rng(12);
    for (int round = 0; round < 200; ++round) {
        const Graph g = random_dag(rng, std::uniform_int_distribution<Id>(1, 12)(rng));
        const std::vector<Id> roots = {0, Id(g.size() / 2), 0};
        for (const Shared shared : {Shared::per_path, Shared::once}) {
            std::vector<std::uint8_t> seen(g.size(), 0);
            std::vector<std::string> expected;
            for (const Id root : roots) reference(g, root, shared, seen, expected);
            CHECK(events(g, roots, shared) == expected);
        }
    }
}

TEST_CASE("a cycle is reported with the path from the root to the child that closes it") {
    // 0 -> 1 -> 2 -> 3, and 3's second child is 1 again.
    const Graph g = {{1}, {2}, {3}, {4, 1}, {}};
    for (const Shared shared : {Shared::per_path, Shared::once}) {
        Recorder r{g, {}};
        std::string message;
        try {
            walk(shared, std::vector<Id>{0}, r);
        } catch (const std::runtime_error& e) {
            message = e.what();
        }
        CHECK(message == "cycle 1/2/3/1");
        CHECK(r.events.back() == "!0/1/2/3/1");
    }
    struct Inspect {
        const Graph& graph;
        std::vector<Id> path{}, loop{};
        std::size_t slot = 99, start = 99;
        const std::vector<Id>& children(Id id) const { return graph[id]; }
        void cycle(const WalkCycle<Id>& c) {
            path.assign(c.path.begin(), c.path.end());
            loop.assign(c.loop().begin(), c.loop().end());
            slot = c.slot;
            start = c.loop_start();
        }
    } inspect{g};
    walk(Shared::once, std::vector<Id>{0}, inspect);
    CHECK(inspect.path == std::vector<Id>{0, 1, 2, 3, 1});
    CHECK(inspect.loop == std::vector<Id>{1, 2, 3, 1});
    CHECK(inspect.start == 1);
    CHECK(inspect.slot == 1);  // 1 is the second child of 3
}

TEST_CASE("a node that is its own child is a cycle of one node") {
    const Graph g = {{0}};
    Recorder r{g, {}};
    CHECK_THROWS_WITH_AS(walk(Shared::per_path, std::vector<Id>{0}, r), "cycle 0/0",
                         std::runtime_error);
}

TEST_CASE("a cycle the visitor lets pass is not entered, and the walk goes on") {
    const Graph g = {{1, 2}, {0}, {}};
    Recorder r{g, {}, false};
    CHECK(walk(Shared::per_path, std::vector<Id>{0}, r));
    CHECK(r.events == std::vector<std::string>{"+0", "+1", "!0/1/0", "-1", "+2", "-2", "-0"});
}

TEST_CASE("a chain a million nodes deep is walked without recursion") {
    constexpr Id kDepth = 1'000'000;
    Graph g(kDepth);
    for (Id id = 0; id + 1 < kDepth; ++id) g[id].push_back(id + 1);
    struct Deepest {
        const Graph& graph;
        std::size_t deepest = 0, entered = 0, left = 0;
        const std::vector<Id>& children(Id id) const { return graph[id]; }
        void enter(std::span<const Id> path) {
            ++entered;
            deepest = std::max(deepest, path.size());
        }
        void leave(std::span<const Id>) { ++left; }
        void cycle(const WalkCycle<Id>&) { FAIL("no cycle here"); }
    } deepest{g};
    walk(Shared::per_path, std::vector<Id>{0}, deepest);
    CHECK(deepest.deepest == kDepth);
    CHECK(deepest.entered == kDepth);
    CHECK(deepest.left == kDepth);
    // A cycle closed at the bottom of the chain is found and named there too.
    g.back().push_back(0);
    Recorder r{g, {}};
    CHECK_THROWS_AS(walk(Shared::once, std::vector<Id>{0}, r), std::runtime_error);
    CHECK(r.events.back().size() > 6 * kDepth);
}

TEST_CASE("follow() false ignores a link, skip_children leaves at once, stop ends the walk") {
    const Graph g = {{1, 2, 3}, {4}, {5}, {}, {}, {}};
    struct Choosy {
        const Graph& graph;
        std::vector<std::string> events{};
        const std::vector<Id>& children(Id id) const { return graph[id]; }
        bool follow(Id id) const { return id != 99 && id != 2; }
        Next enter(std::span<const Id> path) {
            events.push_back(event('+', path.back()));
            if (path.back() == 1) return Next::skip_children;
            if (path.back() == 3) return Next::stop;
            return Next::children;
        }
        void leave(std::span<const Id> path) { events.push_back(event('-', path.back())); }
        void cycle(const WalkCycle<Id>&) {}
    } choosy{g};
    CHECK_FALSE(walk(Shared::per_path, std::vector<Id>{99, 0, 5}, choosy));
    CHECK(choosy.events == std::vector<std::string>{"+0", "+1", "-1", "+3"});
}

TEST_CASE("handles need not be integers: pointers with an index() walk alike") {
    struct Node {
        const char* name;
        std::vector<const Node*> children;
    };
    std::vector<Node> nodes(3);
    nodes[0] = {"root", {&nodes[1], &nodes[2]}};
    nodes[1] = {"a", {&nodes[2]}};
    nodes[2] = {"b", {}};
    struct Names {
        const Node* base;
        std::string out{};
        const std::vector<const Node*>& children(const Node* n) const { return n->children; }
        std::size_t index(const Node* n) const { return std::size_t(n - base); }
        void enter(std::span<const Node* const> path) { out += path.back()->name; }
        void again(std::span<const Node* const> path) {
            out += std::string("=") + path.back()->name;
        }
        void cycle(const WalkCycle<const Node*>&) {}
    } names{nodes.data()};
    walk(Shared::once, std::vector<const Node*>{&nodes[0]}, names);
    CHECK(names.out == "rootab=b");
}

TEST_CASE("children may be added while the walk is under way, and given as spans") {
    // Each node read makes two children until depth 3: a file's inline nodes, read as met.
    struct Growing {
        Graph graph{{}};
        std::vector<Id> depth{0};
        std::string order;
        std::span<const Id> children(Id id) const { return graph[id]; }
        void enter(std::span<const Id> path) {
            const Id id = path.back();
            order += std::to_string(id) + " ";
            if (depth[id] == 2) return;
            for (int k = 0; k < 2; ++k) {
                graph[id].push_back(Id(graph.size()));
                graph.emplace_back();
                depth.push_back(depth[id] + 1);
            }
        }
        void cycle(const WalkCycle<Id>&) { FAIL("no cycle here"); }
    } growing;
    walk(Shared::once, std::vector<Id>{0}, growing);
    CHECK(growing.order == "0 1 3 4 2 5 6 ");
}
