"""Running a tree on a backend: the tick loop, its trace, its progress line and its outputs."""
