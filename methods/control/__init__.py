"""Trial controllers: the leader-follower method (Algorithms 1 and 2) and whole-body SLQ MPC."""

from methods.control.leader_follower_controller import LeaderFollowerController
from methods.control.trial_controller import Observation, RobotObservation
from methods.control.whole_body_mpc_controller import WholeBodyMpcController

__all__ = ["LeaderFollowerController", "Observation", "RobotObservation", "WholeBodyMpcController"]
