"""The coach of S6: scripted expert controllers that show the learner a task, and the demonstrations they record.

The experts read the world's true state (the coach knows the task and where everything is); what they record is
what the learner sees, its observation, with the wheel command chosen at each step (DESIGN §3.8).
"""

from scenarios.coach.demonstration import Demonstration, record
from scenarios.coach.experts import EXPERTS, ChaseBall, Expert, ShootBall, ShootPastOpponent

__all__ = ["EXPERTS", "ChaseBall", "Demonstration", "Expert", "ShootBall", "ShootPastOpponent", "record"]
