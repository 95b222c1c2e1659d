"""What one running app holds: its settings, store, model library and shared limits.

Made once by ``create_app`` (or by a script) and handed to the services; the API reaches it
through the dependencies in ``bondstudio.api.deps``.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

from bondstudio.services.limits import ClientRate
from bondstudio.settings import Settings
from bondstudio.store import ModelStore
from bondstudio.store.library import ModelLibrary


@dataclass
class Services:
    """Everything one running app holds: made in ``create_app``, kept on ``app.state.services``."""

    settings: Settings
    store: ModelStore
    library: ModelLibrary
    #: Simulations that may run at once (HTTP and live channel alike); the rest wait their turn.
    simulation_slots: threading.BoundedSemaphore = field(init=False)
    #: Saves per client address (``BONDSTUDIO_SAVES_PER_MINUTE``).
    save_rate: ClientRate = field(init=False)

    def __post_init__(self) -> None:
        self.simulation_slots = threading.BoundedSemaphore(self.settings.max_simulations)
        self.save_rate = ClientRate(self.settings.saves_per_minute, "saves", "BONDSTUDIO_SAVES_PER_MINUTE")
