"""graspd's Python client: ranked grasps with poses, forces and quality from a graspd
service, as numpy. See README.md beside this package."""

from .client import AsyncClient, AsyncJob, Client, SyncJob
from .types import Contacts, EvaluateResult, Grasp, Job, PoseCheckResult, Pose, ProblemError, SearchResult

__all__ = [
    "AsyncClient", "AsyncJob", "Client", "Contacts", "EvaluateResult", "Grasp", "Job",
    "PoseCheckResult", "Pose", "ProblemError", "SearchResult", "SyncJob",
]
