"""Pictures of hierarchies and execution trees: terminal trees and Graphviz DOT."""
