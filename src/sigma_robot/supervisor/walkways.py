"""Routing around the lines people walk (the waiter's walkway memory, docs/supervisor.md).

A walker who meets a robot standing on his line stops for it (people and the simulator's walkers
yield), and a navigator waiting for the walker to clear its path then waits for ever: the robot
must not stop on the line. When the shortest way to a goal crosses a walkway but a way around it
exists (past the line's end), via_point() gives the first point of that way, for the navigator
to reach before the goal. ROS-free; the planner is a desirability.Desirability."""
import math

import numpy as np
import scipy.ndimage
import scipy.sparse.csgraph

from sigma_robot.supervisor.desirability import grid_graph


def walkway_clearance(grid, walkways):
    """Distance [m] from every cell centre to the nearest walkway point (inf without any)."""
    if not walkways:
        return np.full(grid.shape, np.inf)
    mask = np.ones(grid.shape, bool)
    for x, y in walkways:
        mask[grid.cell(x, y)] = False
    return scipy.ndimage.distance_transform_edt(mask) * grid.resolution


def visible(ok, grid, a, b, step=None):
    """True if every point of the segment a-b (sampled at half a cell) lies on an ok cell."""
    step = step or 0.5 * grid.resolution
    n = max(1, int(math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / step)))
    for k in range(n + 1):
        f = k / float(n)
        if not ok[grid.cell(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))]:
            return False
    return True


def via_point(planner, robot, goal, walkways, radius=0.8, max_detour=8.0, free_near=0.5):
    """(x, y) to drive to before `goal` so that the way keeps `radius` [m] from every walkway
    point, or None when no via point is needed (the shortest path keeps that clearance already),
    or none helps (no such way, or it is more than max_detour [m] longer). Cells within
    free_near [m] of the robot and of the goal count as clear (the robot may stand near a line;
    it leaves it). The via point is the farthest point along the clear way that the robot sees
    in a straight clear line; reached, the caller asks again from there."""
    g = planner.grid
    clear = walkway_clearance(g, walkways)
    X, Y = g.centres()
    near = (np.hypot(X - robot[0], Y - robot[1]) < free_near) | \
           (np.hypot(X - goal[0], Y - goal[1]) < free_near)
    ok = planner.feasible & ((clear >= radius) | near)
    rc, gc = g.cell(robot[0], robot[1]), g.cell(goal[0], goal[1])
    if not (ok[rc] and ok[gc]):
        return None
    direct = planner.path_cost(robot[0], robot[1])[gc]
    C = g.shape[1]
    d, pred = scipy.sparse.csgraph.dijkstra(grid_graph(ok, g.resolution), directed=False,
                                            indices=rc[0] * C + rc[1], return_predecessors=True)
    around = d[gc[0] * C + gc[1]]
    if not np.isfinite(around) or around > direct + max_detour:
        return None
    if around <= direct + 1e-6 or visible(ok, g, robot, goal):
        return None                  # the shortest way is clear already
    path, k = [], gc[0] * C + gc[1]  # the clear way, goal -> robot
    while k >= 0 and k != rc[0] * C + rc[1]:
        path.append(g.point(*divmod(k, C)))
        k = pred[k]
    for p in path:                   # farthest first
        if visible(ok, g, robot, p):
            return p
    return path[-1] if path else None
