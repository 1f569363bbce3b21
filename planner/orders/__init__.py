"""Orders: a long-lived fleet that takes goals while its robots work (see ``fleet``)."""

from planner.orders.errors import OrderError, OrderRefused
from planner.orders.fleet import Fleet, OrdersChanged, open_fleet
from planner.orders.model import Order, OrderEvent, OrderState
from planner.orders.steps import Arrival

__all__ = [
    "Arrival",
    "Fleet",
    "Order",
    "OrderError",
    "OrderEvent",
    "OrderRefused",
    "OrderState",
    "OrdersChanged",
    "open_fleet",
]
