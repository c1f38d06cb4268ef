"""The command line's list of learning domains is the one the domains package defines."""

from taskhier.cli.domains import VARIANTS
from taskhier.domains.learning_domains import DOMAINS


def test_the_cli_offers_every_domain_with_its_variants_in_order() -> None:
    assert {name: domain.variants for name, domain in DOMAINS.items()} == VARIANTS
