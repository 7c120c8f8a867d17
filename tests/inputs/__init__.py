"""Tests of the sawtooth scene decks (inputs/) and of fix flow/strata as the deck uses it."""
