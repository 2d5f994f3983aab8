from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_reproduction'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='GMM/BIC, GMR, humanoid whole-body control and trajectory optimisation.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'reproduction = ts_reproduction.reproduction_node:main',
            'ts_reproduce = ts_reproduction.cli:main',
        ],
    },
)
