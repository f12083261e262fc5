"""The paper's experiment matrix in simulation, and the paper's own figures to compare with."""
