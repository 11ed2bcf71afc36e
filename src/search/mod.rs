//! Grasp search: candidate contact sets, scores, constraints, ranking.
