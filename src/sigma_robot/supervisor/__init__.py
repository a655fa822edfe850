"""The supervisor: behaviours (thin clients of the C++ nodes with small interfaces), speech,
face, the robot's web page, and the task policies (José the waiter's FSA and goal planner).

Policies see only the behaviours' small interfaces (start/poll/cancel, level(), clusters(),
say(), ...), so every policy is tested with the behaviours replaced by the fakes in
``sigma_robot.supervisor.fakes``. See docs/supervisor.md.
"""
