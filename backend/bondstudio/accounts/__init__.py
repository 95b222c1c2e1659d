"""Who is asking, and what they may do: accounts, sessions, owned models and share links,
classes with their exercises and submissions, and the teacher's live session.

Off by default on loopback (``BONDSTUDIO_AUTH``, see ``bondstudio.settings``): every request is
then the one :data:`~bondstudio.accounts.identity.LOCAL` user, who may do everything, and
``make run`` stays login-free. Rows live beside the saved models (``bondstudio.store.tables``).
"""
