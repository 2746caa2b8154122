"""The rope-sway monitor: the rope's state estimated online from the building's measured
motion and the car's position, and the operating mode it advises."""
