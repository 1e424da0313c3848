// The one depth-first walk over a graph of nodes: a Scene, or a file's node list before it is
// one. An explicit stack, so a chain of any depth costs heap memory, not call frames, and a child
// that is its own ancestor is handed to the visitor with the path that closes the loop. What a
// node is (an index, a pointer), what its children are and what happens on the way are the
// visitor's; there is no depth limit (no walk had one): memory is the limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <type_traits>
#include <vector>

namespace baryon::scene {

// How often a node that several paths reach (a shared subtree, instancing) is entered.
enum class Shared {
    per_path,  // once per path from a root: flatten() draws a shared subtree once per path
    once,      // the first time only; later arrivals go to the visitor's again()
};

// What a visitor's enter() asks of the walk next (an enter() returning void means `children`).
enum class Next {
    children,       // walk the node's children, then leave it
    skip_children,  // leave it at once
    stop,           // end the walk: no further calls, not even leave()
};

// A child that is its own ancestor. `path` runs from the root to that child, which therefore
// appears twice: at loop_start() and last. It is child number `slot` of path[path.size() - 2].
template <class Handle>
struct WalkCycle {
    std::span<const Handle> path;
    std::size_t slot = 0;

    std::size_t loop_start() const {
        std::size_t i = 0;
        while (!(path[i] == path.back())) ++i;
        return i;
    }
    // From the child's first appearance to its second: every node around the loop.
    std::span<const Handle> loop() const { return path.subspan(loop_start()); }
};

// walk(shared, roots, visitor): depth first from each root in turn, children in their order,
// every node entered before its children and left after them. Returns false when enter() asked
// to stop. `roots` is any range of handles (a vector, a span; to start from every node, a vector
// filled by std::iota). `visitor` has, with path a std::span<const Handle> from the root to the
// node concerned (its last element):
//   children(h)  required: h's children, a sized random-access range of handles (a vector by
//                reference, a span). Asked again for every next child, so it must be cheap; it
//                may grow meanwhile.
//   cycle(const WalkCycle<Handle>&)  required: throw to refuse the graph; on return the child is
//                not entered (as a node reached again is not).
//   follow(h) -> bool  optional, first for every root and child: false ignores that link
//                (nothing else is called for it). The place to refuse or skip an index out of
//                range: the walk itself indexes its marks by it.
//   enter(path) -> void or Next  optional.
//   leave(path)  optional: once for every node entered (its children skipped or not), unless
//                the walk stopped.
//   again(path)  optional, Shared::once only: path.back() was entered and left before, so it is
//                not entered now.
//   index(h) -> std::size_t  optional: a dense number for h (default: h itself, for integer
//                handles). The walk keeps one byte per number up to the largest met.
// A visitor is an object (a small struct holding references), so every call can be inlined.
template <class Roots, class Visitor>
bool walk(Shared shared, const Roots& roots, Visitor&& visitor);

namespace detail {

template <class Handle, class Visitor>
class GraphWalk {
  public:
    GraphWalk(Shared shared, Visitor& visitor) : shared_(shared), visitor_(visitor) {}

    // Every node below `root` (marks stay from earlier roots). False when stopped.
    bool from(const Handle& root) {
        if (!reach(root, 0)) return false;
        while (!path_.empty()) {
            const auto& children = visitor_.children(path_.back());
            std::size_t& next = next_.back();
            if (next == std::size(children)) {
                leave();
                continue;
            }
            // Copied before reach(): entering may grow the graph and the stacks.
            const Handle child = children[next];
            const std::size_t slot = next++;
            if (!reach(child, slot)) return false;
        }
        return true;
    }

  private:
    enum : std::uint8_t { unseen, on_path, finished };

    std::span<const Handle> path() const { return path_; }

    std::uint8_t& mark(const Handle& h) {
        std::size_t i;
        if constexpr (requires { visitor_.index(h); }) {
            i = visitor_.index(h);
        } else {
            static_assert(std::is_integral_v<Handle>,
                          "walk(): a handle that is not an integer needs visitor.index(h)");
            i = static_cast<std::size_t>(h);
        }
        if (i >= marks_.size()) marks_.resize(i + 1, unseen);
        return marks_[i];
    }

    // h reached as a root (slot 0) or as child `slot` of path_.back(). False when stopped.
    bool reach(const Handle& h, std::size_t slot) {
        if constexpr (requires { visitor_.follow(h); })
            if (!visitor_.follow(h)) return true;
        std::uint8_t& m = mark(h);
        if (m != unseen) {
            const bool cycle = m == on_path;
            path_.push_back(h);
            if (cycle) {
                visitor_.cycle(WalkCycle<Handle>{path(), slot});
            } else if constexpr (requires { visitor_.again(path()); }) {
                visitor_.again(path());
            }
            path_.pop_back();
            return true;
        }
        m = on_path;
        path_.push_back(h);
        next_.push_back(0);
        Next next = Next::children;
        if constexpr (requires { visitor_.enter(path()); }) {
            if constexpr (std::is_void_v<decltype(visitor_.enter(path()))>)
                visitor_.enter(path());
            else
                next = visitor_.enter(path());
        }
        if (next == Next::stop) return false;
        if (next == Next::skip_children) leave();
        return true;
    }

    void leave() {
        if constexpr (requires { visitor_.leave(path()); }) visitor_.leave(path());
        mark(path_.back()) = shared_ == Shared::once ? finished : unseen;
        path_.pop_back();
        next_.pop_back();
    }

    Shared shared_;
    Visitor& visitor_;
    std::vector<Handle> path_;       // the current path, root first
    std::vector<std::size_t> next_;  // per node on it: the slot of the next child to take
    std::vector<std::uint8_t> marks_;
};

}  // namespace detail

template <class Roots, class Visitor>
bool walk(Shared shared, const Roots& roots, Visitor&& visitor) {
    using Handle = std::remove_cvref_t<decltype(*std::begin(roots))>;
    detail::GraphWalk<Handle, std::remove_reference_t<Visitor>> graph_walk(shared, visitor);
    for (const Handle& root : roots)
        if (!graph_walk.from(root)) return false;
    return true;
}

}  // namespace baryon::scene
