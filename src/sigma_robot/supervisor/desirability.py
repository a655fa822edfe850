"""José's goal planner (thesis §2.3.3): the goal is argmax_x D(x, t) with

    D = P_p - w_o^2 C_o - w_h^2 C_h - w_c^2 C_c          (w_o 3.0, w_h 1.0, w_c 0.2)
    C_c = c(x_r(t), x)                                  planned-path length robot -> x [m]
    C_o = max(0, 1 - d_o(x) / clearance)                obstacle PROXIMITY (our choice, below)
    C_h = sum_{tau=1..tau_max} m^{c(x, x_r(t - tau))} h^tau     (m 0.75, h 0.9, tau_max 10)

Choices the thesis leaves open (docs/supervisor.md, DIGEST §11):
- C_o as printed (min_i ||x - o_i||, the distance to the nearest obstacle) would reward hugging
  walls; the text says it is the cost of *proximity*, so C_o is a linear ramp from 1 at an
  obstacle to 0 at `clearance` (1 m) and beyond. Cells closer than `min_clearance` (robot radius
  + margin) or unreachable are not candidates at all (D = -inf).
- x_r(t - tau) are the robot's past *stopping places* (where it served, wandered to, or failed
  to get to), tau = 1 the most recent; c(., .) is the planned-path length in metres, so a place
  2 m from the last service is penalised by 0.75^2 * 0.9 = 0.51. tau_max = 10 (h^10 = 0.35).
- P_p is the people map (values 0-1 per cell) or, from `people` clusters, the probability
  that someone is there: 1 - prod_i (1 - min(1, w_i) exp(-r_i^2 / 2 sigma^2)) (sigma 0.5 m).
  Being a probability (<= 1), one service (C_h = 0.9 on the spot) makes any other group more
  desirable, so every group is offered food before a group is offered it twice; a bigger group
  covers more cells near 1, so the robot lingers around it (thesis: "stays longer").
With nobody detected D is made of costs only; the robot's current place is in the history, so the
maximum lies a few metres away in unvisited space: it wanders.
"""
import math

import numpy as np
import scipy.ndimage
import scipy.sparse
import scipy.sparse.csgraph


class Grid(object):
    """A static occupancy grid: occupied[row, col] (row = y), resolution [m], origin (x, y) of
    cell (0, 0)'s corner."""

    def __init__(self, occupied, resolution, origin=(0.0, 0.0)):
        self.occupied = np.asarray(occupied, bool)
        if self.occupied.ndim != 2 or self.occupied.size == 0:
            raise ValueError('grid: occupancy must be a non-empty 2-D array')
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]))
        self.shape = self.occupied.shape

    @classmethod
    def from_msg(cls, msg, threshold=50):
        """From a nav_msgs/OccupancyGrid (unknown cells count as occupied)."""
        info = msg.info
        a = np.asarray(msg.data, np.int16).reshape(info.height, info.width)
        return cls((a >= threshold) | (a < 0), info.resolution,
                   (info.origin.position.x, info.origin.position.y))

    def cell(self, x, y):
        """(row, col) of a world point, clipped into the grid."""
        c = int(math.floor((x - self.origin[0]) / self.resolution))
        r = int(math.floor((y - self.origin[1]) / self.resolution))
        return (min(max(r, 0), self.shape[0] - 1), min(max(c, 0), self.shape[1] - 1))

    def point(self, r, c):
        """World (x, y) of a cell centre."""
        return (self.origin[0] + (c + 0.5) * self.resolution,
                self.origin[1] + (r + 0.5) * self.resolution)

    def centres(self):
        """(X, Y) arrays of cell-centre coordinates."""
        rr, cc = np.mgrid[0:self.shape[0], 0:self.shape[1]]
        return (self.origin[0] + (cc + 0.5) * self.resolution,
                self.origin[1] + (rr + 0.5) * self.resolution)


def grid_graph(feasible, resolution):
    """8-connected graph over the feasible cells (edge = metres; no corner cutting)."""
    R, C = feasible.shape
    f = feasible
    rows, cols, w = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        rr, cc = np.meshgrid(np.arange(0, R - dr), np.arange(max(0, -dc), C - max(0, dc)),
                             indexing='ij')
        r2, c2 = rr + dr, cc + dc
        ok = f[rr, cc] & f[r2, c2]
        if dr and dc:     # a diagonal step needs both side cells free
            ok &= f[rr, c2] & f[r2, cc]
        rows.append((rr * C + cc)[ok])
        cols.append((r2 * C + c2)[ok])
        w.append(np.full(int(ok.sum()), resolution * (math.sqrt(2.0) if dr and dc else 1.0)))
    rows, cols, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(w)
    return scipy.sparse.csr_matrix((w, (rows, cols)), shape=(R * C, R * C))


class Desirability(object):
    def __init__(self, grid, w_o=3.0, w_h=1.0, w_c=0.2, m=0.75, h=0.9, tau_max=10,
                 clearance=1.0, min_clearance=0.35, people_sigma=0.5):
        self.grid = grid
        self.w_o, self.w_h, self.w_c, self.m, self.h = w_o, w_h, w_c, m, h
        self.tau_max, self.clearance, self.min_clearance = tau_max, clearance, min_clearance
        self.people_sigma = people_sigma
        g = grid
        if g.occupied.any():
            d = scipy.ndimage.distance_transform_edt(~g.occupied) * g.resolution
        else:
            d = np.full(g.shape, np.inf)
        self.obstacle_distance = d
        self.C_o = np.clip(1.0 - d / clearance, 0.0, 1.0)
        self.feasible = d >= min_clearance
        self._graph = grid_graph(self.feasible, self.grid.resolution)
        self._cache = {}

    def path_cost(self, x, y):
        """Planned-path length [m] from (x, y) to every cell (inf: unreachable). A start cell that
        is not feasible starts from the nearest feasible cell (plus that distance)."""
        r, c = self.grid.cell(x, y)
        key = (r, c)
        if key in self._cache:
            return self._cache[key]
        extra = 0.0
        if not self.feasible[r, c]:
            fr, fc = np.nonzero(self.feasible)
            if fr.size == 0:
                raise ValueError('desirability: the grid has no cell with %.2f m clearance'
                                 % self.min_clearance)
            k = np.argmin((fr - r) ** 2 + (fc - c) ** 2)
            extra = math.hypot(fr[k] - r, fc[k] - c) * self.grid.resolution
            r, c = fr[k], fc[k]
        d = scipy.sparse.csgraph.dijkstra(self._graph, directed=False,
                                          indices=r * self.grid.shape[1] + c)
        d = d.reshape(self.grid.shape) + extra
        if len(self._cache) > 64:
            self._cache.clear()
        self._cache[key] = d
        return d

    def people_term(self, people):
        """P_p, a probability: an array of the grid's shape (the people map, 0-1) is used as it
        is; (x, y, weight) clusters become 1 - prod_i (1 - min(1, w_i) exp(-r_i^2 / 2 sigma^2))
        (the chance that someone is there)."""
        if isinstance(people, np.ndarray):
            if people.shape != self.grid.shape:
                raise ValueError('desirability: people map shape %s != grid shape %s'
                                 % (people.shape, self.grid.shape))
            return people.astype(float)
        X, Y = self.grid.centres()
        none = np.ones(self.grid.shape)
        for x, y, w in people:
            none *= 1.0 - min(1.0, max(0.0, w)) * np.exp(
                -((X - x) ** 2 + (Y - y) ** 2) / (2.0 * self.people_sigma ** 2))
        return 1.0 - none

    def history_term(self, history):
        """C_h for the stopping places `history` (oldest first; the last one is tau = 1)."""
        C = np.zeros(self.grid.shape)
        for tau, (x, y) in enumerate(reversed(list(history)[-self.tau_max:]), start=1):
            c = self.path_cost(x, y)
            with np.errstate(over='ignore', invalid='ignore'):
                C += np.where(np.isfinite(c), self.m ** c, 0.0) * self.h ** tau
        return C

    def evaluate(self, robot, people, history=()):
        """dict of the terms' arrays (P_p, C_o, C_h, C_c) and D (-inf where infeasible)."""
        Cc = self.path_cost(robot[0], robot[1])
        Pp = self.people_term(people)
        Ch = self.history_term(history)
        D = Pp - self.w_o ** 2 * self.C_o - self.w_h ** 2 * Ch - self.w_c ** 2 * Cc
        D = np.where(self.feasible & np.isfinite(Cc), D, -np.inf)
        return {'D': D, 'P_p': Pp, 'C_o': self.C_o, 'C_h': Ch, 'C_c': Cc}

    def best(self, robot, people, history=()):
        """(x, y, D) of the most desirable cell centre, or None when no cell is reachable."""
        D = self.evaluate(robot, people, history)['D']
        k = int(np.argmax(D))
        r, c = divmod(k, self.grid.shape[1])
        if not np.isfinite(D[r, c]):
            return None
        x, y = self.grid.point(r, c)
        return (x, y, float(D[r, c]))

    def value_at(self, robot, people, history, x, y):
        """D at the cell holding (x, y)."""
        return float(self.evaluate(robot, people, history)['D'][self.grid.cell(x, y)])

    def serving_pose(self, robot, target, people_xy=(), distance=0.9, min_person_distance=0.6,
                     avoid=(), avoid_radius=0.5, walkways=(), walk_clearance=0.9):
        """Where to stand to serve at `target`: the reachable feasible point at `distance` from it
        (16 directions) that is closest by path from the robot, at least min_person_distance
        from every person, avoid_radius from every point of `avoid` (goals that failed) and
        walk_clearance from every point of `walkways` (where people walked), facing the
        target. None when there is none."""
        cost = self.path_cost(robot[0], robot[1])
        best = None
        for k in range(16):
            a = 2.0 * math.pi * k / 16
            x, y = target[0] + distance * math.cos(a), target[1] + distance * math.sin(a)
            r, c = self.grid.cell(x, y)
            if not self.feasible[r, c] or not np.isfinite(cost[r, c]):
                continue
            if any(math.hypot(x - px, y - py) < min_person_distance for px, py in people_xy):
                continue
            if any(math.hypot(x - ax, y - ay) < avoid_radius for ax, ay in avoid):
                continue
            if any(math.hypot(x - wx, y - wy) < walk_clearance for wx, wy in walkways):
                continue
            if best is None or cost[r, c] < best[0]:
                best = (cost[r, c], x, y)
        if best is None:
            return None
        return (best[1], best[2], math.atan2(target[1] - best[2], target[0] - best[1]))
