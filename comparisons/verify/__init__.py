"""Verification flows of the SPAM fluid (`spamcv verify`): flows with known solutions, swept over resolution."""
