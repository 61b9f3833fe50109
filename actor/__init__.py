"""rae-logic: refinement acting and planning (Ghallab, Nau & Traverso, ch. 3).

    from actor import load_domain
    dom = load_domain("domains/containers.pl")
    result = dom.plan("put_in_pile(c1,p2)")
    result.status, result.plan, result.tree
"""
from .domain import Domain, load_domain
from .errors import Diagnostic, DomainError, EngineError, RaeError
from .results import Instance, PlanResult, Stats, Status, TreeNode

__all__ = ["Domain", "load_domain", "Diagnostic", "DomainError", "EngineError", "RaeError",
           "Instance", "PlanResult", "Stats", "Status", "TreeNode"]
