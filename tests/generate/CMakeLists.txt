# tests for generate
