"""explore_sim.launch and observable_surface run as a user runs them, for the end-to-end test and
the exploration benchmark: each launch on a ROS master of its own (a free port), so that runs
never share a graph."""
import os
import socket
import subprocess


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def words(values):
    """Numbers as one launch argument: "x y z ..."."""
    return " ".join("%.4f" % v for v in values)


def run_explore_sim(log_path, timeout_s=None, **args):
    """roslaunch polyhedral_exploration explore_sim.launch NAME:=VALUE ... on its own master,
    its output to log_path; the CompletedProcess (the launch ends when the exploration does)."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
    command = ["roslaunch", "-p", str(port), "polyhedral_exploration", "explore_sim.launch"] + \
        ["%s:=%s" % kv for kv in args.items()]
    with open(log_path, "w") as log:
        return subprocess.run(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                              timeout=timeout_s, check=False)


def observable_surface(scene, bounds, start, output, density=None, trajectory=None, check=True):
    """The ground-truth samples of `scene` within `bounds`, written to `output`
    (observable_surface): marked observable from the free space reachable from `start` (x y z),
    or from the poses of `trajectory` (a TUM file) when given. The CompletedProcess (stderr kept:
    the tool's one-line reason when it fails)."""
    command = ["rosrun", "polyhedral_exploration", "observable_surface", "--scene", scene,
               "--bounds", words(bounds), "--output", output]
    command += ["--trajectory", trajectory] if trajectory else ["--start", words(start[:3])]
    if density is not None:
        command += ["--density", str(density)]
    return subprocess.run(command, check=check, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True)
